# Where launch/machines.launch puts the nodes: the influence coordinator on the master host, K
# influence workers and the distill node (with its workers) on a worker host. Every key is an arg
# of machines.launch and these values are its defaults; for your hosts copy this file, edit it and
#   roslaunch ftncfm_bringup machines.launch $(rosrun ftncfm_bringup machines_args.py my_machines.yaml)
# (docs/machines.md: SSH keys, known_hosts, the workspace on the worker host, ROS_IP).

# The host that runs roscore (and usually roslaunch): the influence coordinator starts here.
# An address of this machine starts it locally; any other address starts it over SSH.
master_address: localhost
master_user: ""                  # SSH user; "" = yours (or ~/.ssh/config's User)
master_ssh_port: 22
master_env_loader: ""            # path of scripts/env_loader.sh ON that host; "" = where it lies here
master_ros_ip: ""                # address its nodes advertise; "" = source of its route to the master

# The host of the influence workers and the distill node.
worker_address: 192.168.1.20
worker_user: ""
worker_ssh_port: 22
worker_env_loader: ""            # "" = the same path as here (the workspace at one path on all hosts)
worker_ros_ip: ""

influence_workers: 2             # K influence_worker nodes on the worker host
distill_workers: 0               # distill_worker nodes beside distill_node (0: tasks run in the node)
threads: 1                       # torch threads per node
influence_overrides: ""          # a YAML of influence_coordinator parameters loaded over its config
