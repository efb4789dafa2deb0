cmake_minimum_required(VERSION 3.8)
project(fgnp_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/WorldState.msg"
  "msg/GenerationStats.msg"
  "msg/ActiveNode.msg"
  "srv/ResetEpisode.srv"
  "srv/LoadGenome.srv"
  DEPENDENCIES geometry_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
