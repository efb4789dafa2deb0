# rosdep keys for FGNP's dependencies that have no Debian/Ubuntu package, installed with pip
# (on Ubuntu 24.04 into a venv: PEP 668 refuses a system-wide pip install). The versions
# used and tested are pinned in requirements.txt. To use these keys:
#   echo "yaml file://$PWD/rosdep/fgnp.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/10-fgnp.list
#   rosdep update
python3-pymunk-pip:
  debian:
    pip:
      packages: [pymunk]
  ubuntu:
    pip:
      packages: [pymunk]
python3-rosbags-pip:
  debian:
    pip:
      packages: [rosbags]
  ubuntu:
    pip:
      packages: [rosbags]
python3-foxglove-sdk-pip:
  debian:
    pip:
      packages: [foxglove-sdk]
  ubuntu:
    pip:
      packages: [foxglove-sdk]
python3-cma-pip:
  debian:
    pip:
      packages: [cma]
  ubuntu:
    pip:
      packages: [cma]
python3-mcap-pip:
  debian:
    pip:
      packages: [mcap]
  ubuntu:
    pip:
      packages: [mcap]
