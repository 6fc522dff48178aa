<?xml version="1.0"?>
<package format="3">
  <name>pcl_fan_mesh</name>
  <version>0.1.0</version>
  <description>Fan-Meshes surface reconstruction (Yan, Meng, Zha) as a PCL module: fast local
    triangulation of dense scanned point clouds by triangle fans, with local remeshing and the
    Triangle Selection Record; no normals needed.</description>
  <maintainer email="dev@pcl-fan-mesh.invalid">pcl_fan_mesh developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>
  <depend>flann</depend>
  <depend>boost</depend>
  <depend>vtk</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>
