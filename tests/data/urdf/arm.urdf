<?xml version="1.0"?>
<!-- A small arm for the URDF import tests (tests/model/urdf_import_test.cc
     holds the expectations computed by hand from these numbers).
     base (box) -j1 continuous- link1 (cylinder, rotated inertial frame)
     -j2 revolute- link2 (STL mesh through package://) -j3 prismatic- link3
     (sphere) -tool_mount fixed- tool (no inertial: a frame; OBJ mesh, relative path). -->
<robot name="test_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="5"/>
      <inertia ixx="0.07083333333333333" iyy="0.07083333333333333" izz="0.13333333333333333"
               ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><box size="0.4 0.4 0.1"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 2"/>
    <limit effort="80" velocity="2"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="link1">
    <inertial>
      <!-- principal moments 0.1, 0.3, 0.2 about axes turned 45 degrees about z -->
      <origin xyz="0 0 0.25" rpy="0 0 0.78539816339744831"/>
      <mass value="2"/>
      <inertia ixx="0.1" iyy="0.3" izz="0.2" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.25"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
    </collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="1.5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.2"/>
      <mass value="1"/>
      <inertia ixx="0.014166666666666666" iyy="0.014166666666666666" izz="0.0016666666666666668"
               ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <geometry><mesh filename="package://arm_description/meshes/link2.stl"/></geometry>
    </collision>
  </link>
  <joint name="j3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.4"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <link name="link3">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.05 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool">
    <collision>
      <geometry><mesh filename="meshes/tool.obj"/></geometry>
    </collision>
  </link>
</robot>
