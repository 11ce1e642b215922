# record_demos_node parameters (private namespace). Every parameter, its unit and default.
image_width: 128          # camera image width [px], default 128
image_height: 128         # camera image height [px], default 128
render_backend: auto      # auto (EGL, then OSMesa; env FTNCFM_GL_BACKEND overrides) | egl | osmesa
compression: none         # bag chunk compression: none | lz4 | bz2 (a goal's non-empty field overrides)
image_format: raw         # raw (sensor_msgs/Image rgb8) | jpeg | png (CompressedImage); goal overrides
jpeg_quality: 95          # JPEG quality [0-100], default 95
action_noise: 0.0         # std [m/s] of Gaussian noise on the executed (not recorded) velocity (DART), default 0
max_attempts_factor: 2    # a task gives up after episodes_per_task * this many expert attempts
default_output_dir: demos # bag directory when a goal's output_dir is empty (relative to the node's cwd)
publish_frames: true      # republish recorded frames on ~camera/image_raw (only while subscribed)
