#!/usr/bin/env python3
"""A small generated scene for embedding_node and rviz (embedding.launch demo:=true, the docs
screenshot): three tasks' feature vectors as FeatureChunks, stage-1/2 weight records with the top
5 % per task as elites, a few synthetic samples near the heavily weighted real ones, and an
original / counterexample image pair. Everything latched, everything from ~seed."""
import numpy as np
import rospy
from ftncfm_msgs.msg import FeatureChunk, FeatureVector, InfluenceRecord, InfluenceRecordArray
from sensor_msgs.msg import Image

TASKS = ['pick the blue cylinder', 'push the red cube left of the bowl', 'reach the green ball']


def chunk(features, stamp, dataset_id):
    msg = FeatureChunk()
    msg.header.stamp = stamp
    msg.dataset_id = dataset_id
    msg.chunk_index, msg.chunk_count = 0, 1
    msg.total_samples = len(features)
    msg.dimension = len(features[0].h)
    msg.features = features
    return msg


def image(rgb_of_pixel, stamp):
    """A 64 x 64 rgb8 image: table, bowl and the key object (moved in the counterexample)."""
    msg = Image()
    msg.header.stamp = stamp
    msg.height = msg.width = 64
    msg.encoding = 'rgb8'
    msg.step = 64 * 3
    pixels = np.zeros((64, 64, 3), np.uint8)
    ys, xs = np.mgrid[0:64, 0:64]
    pixels[:] = (150, 120, 90)
    rgb_of_pixel(pixels, xs, ys)
    msg.data = pixels.tobytes()
    return msg


def main():
    rospy.init_node('embedding_demo_scene')
    rng = np.random.default_rng(rospy.get_param('~seed', 7))
    per_task = rospy.get_param('~samples_per_task', 80)
    dim = 24
    stamp = rospy.Time.now()
    centres = rng.normal(0.0, 1.6, (len(TASKS), dim))
    drift = rng.normal(0.0, 1.0, (len(TASKS), dim))  # each task's episodes spread along a line
    real, records, synthetic = [], [], []
    for t, task in enumerate(TASKS):
        phase = rng.uniform(-1.0, 1.0, per_task)
        h = centres[t] + phase[:, None] * drift[t] + rng.normal(0.0, 0.35, (per_task, dim))
        # Helpful samples sit at one end of the task's spread (a smooth score plus noise).
        base = 1.0 + 0.8 * phase + rng.normal(0.0, 0.25, per_task)
        elites = set(np.argsort(-base)[:max(1, int(round(0.05 * per_task)))])
        for i in range(per_task):
            f = FeatureVector()
            f.id.bag, f.id.episode, f.id.step = 'demo_%d' % t, i // 20, i % 20
            f.task = task
            f.h = h[i].astype(np.float32).tolist()
            real.append(f)
            r = InfluenceRecord()
            r.id, r.task, r.base_score, r.elite = f.id, task, float(base[i]), i in elites
            delta = rng.normal(0.8, 0.5) if r.elite else 0.0
            r.delta = delta
            r.refined_weight = float(base[i] * (1.0 + np.tanh(delta))) if r.elite else float(base[i])
            records.append(r)
        # The coreset: a few synthetic samples drawn near the heavily weighted real ones.
        heavy = np.argsort(-base)[:12]
        for k in range(4):
            s = FeatureVector()
            s.id.bag, s.id.episode, s.id.step = 'synthetic', t * 4 + k, 0
            s.task = task
            s.h = (h[rng.choice(heavy)] + rng.normal(0.0, 0.2, dim)).astype(np.float32).tolist()
            synthetic.append(s)
    weights = np.array([max(r.refined_weight, 0.0) for r in records])
    probabilities = 0.95 * weights / weights.sum() + 0.05 / len(records)
    for r, p in zip(records, probabilities):
        r.sampling_probability = float(p)

    pubs = {
        'features': rospy.Publisher('~features', FeatureChunk, queue_size=1, latch=True),
        'synthetic': rospy.Publisher('~synthetic_features', FeatureChunk, queue_size=1, latch=True),
        'records': rospy.Publisher('~records', InfluenceRecordArray, queue_size=1, latch=True),
        'original': rospy.Publisher('/contrast_node/original', Image, queue_size=1, latch=True),
        'counterexample': rospy.Publisher('/contrast_node/counterexample', Image, queue_size=1,
                                          latch=True),
    }
    pubs['features'].publish(chunk(real, stamp, 'demo'))
    pubs['synthetic'].publish(chunk(synthetic, stamp, 'demo-coreset'))
    array = InfluenceRecordArray()
    array.header.stamp, array.dataset_id, array.records = stamp, 'demo', records
    pubs['records'].publish(array)

    def scene(cube_x):
        def paint(pixels, xs, ys):
            pixels[(xs - 40) ** 2 + (ys - 36) ** 2 < 64] = (230, 230, 230)  # bowl
            pixels[(abs(xs - cube_x) < 5) & (abs(ys - 38) < 5)] = (200, 30, 30)  # red cube
        return paint
    pubs['original'].publish(image(scene(22), stamp))        # the cube left of the bowl
    pubs['counterexample'].publish(image(scene(56), stamp))  # moved right: contradicts "left of"
    rospy.spin()


if __name__ == '__main__':
    main()
