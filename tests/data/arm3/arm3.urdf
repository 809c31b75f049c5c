<?xml version="1.0"?>
<!-- A small planar arm of the project's own (issue 34): three revolute joints
     about y, links folding back onto each other and onto the base, so that
     self-collision is reachable in the plane. Cylinders of radius 0.03 m;
     inertias of solid cylinders about their centres (m (3 r^2 + L^2) / 12,
     m r^2 / 2). The ranges are wide (shoulder +-2.6, elbow and wrist +-2.9 rad)
     so that the searched inputs seldom reach an end stop, whose stored energy
     E_A does not count (premise S1). -->
<robot name="arm3">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="5"/>
      <inertia ixx="0.041666666666666664" iyy="0.041666666666666664" izz="0.075"
               ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><box size="0.3 0.3 0.1"/></geometry>
    </collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="3"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.2"/>
      <mass value="2"/>
      <inertia ixx="0.02712" iyy="0.02712" izz="0.0009" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.2"/>
      <geometry><cylinder radius="0.03" length="0.4"/></geometry>
    </collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0 0 0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="3"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0 0 0.175"/>
      <mass value="1.5"/>
      <inertia ixx="0.01565" iyy="0.01565" izz="0.000675" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.175"/>
      <geometry><cylinder radius="0.03" length="0.35"/></geometry>
    </collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="fore"/>
    <child link="hand"/>
    <origin xyz="0 0 0.35"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="20" velocity="3"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.15"/>
      <mass value="1"/>
      <inertia ixx="0.007725" iyy="0.007725" izz="0.00045" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
    </collision>
  </link>
</robot>
