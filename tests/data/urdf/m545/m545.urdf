<?xml version="1.0"?>
<!-- written by apverify from model/data/m545.yaml -->
<robot name="m545">
  <link name="chassis">
    <inertial>
      <origin xyz="-0.05 0 0.075" rpy="0 0 0"/>
      <mass value="4300"/>
      <inertia ixx="757" ixy="0" ixz="0" iyy="1731.6" iyz="0" izz="2185.8"/>
    </inertial>
    <collision>
      <!-- box 2.1 x 1.3 x 0.65 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/chassis_0.obj"/></geometry>
    </collision>
  </link>
  <link name="leg_front_left">
    <inertial>
      <origin xyz="0.9894 0 0" rpy="0 0 0"/>
      <mass value="300"/>
      <inertia ixx="4.5" ixy="0" ixz="0" iyy="100.3" iyz="0" izz="100.3"/>
    </inertial>
    <collision>
      <!-- box 1.9788 x 0.3 x 0.3 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/leg_front_left_0.obj"/></geometry>
    </collision>
  </link>
  <link name="leg_front_right">
    <inertial>
      <origin xyz="0.9894 0 0" rpy="0 0 0"/>
      <mass value="300"/>
      <inertia ixx="4.5" ixy="0" ixz="0" iyy="100.3" iyz="0" izz="100.3"/>
    </inertial>
    <collision>
      <!-- box 1.9788 x 0.3 x 0.3 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/leg_front_right_0.obj"/></geometry>
    </collision>
  </link>
  <link name="leg_rear_left">
    <inertial>
      <origin xyz="0.5411 0 0" rpy="0 0 0"/>
      <mass value="300"/>
      <inertia ixx="4.5" ixy="0" ixz="0" iyy="31.5" iyz="0" izz="31.5"/>
    </inertial>
    <collision>
      <!-- box 1.0822 x 0.3 x 0.3 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/leg_rear_left_0.obj"/></geometry>
    </collision>
  </link>
  <link name="leg_rear_right">
    <inertial>
      <origin xyz="0.5411 0 0" rpy="0 0 0"/>
      <mass value="300"/>
      <inertia ixx="4.5" ixy="0" ixz="0" iyy="31.5" iyz="0" izz="31.5"/>
    </inertial>
    <collision>
      <!-- box 1.0822 x 0.3 x 0.3 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/leg_rear_right_0.obj"/></geometry>
    </collision>
  </link>
  <link name="wheel_front_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="250"/>
      <inertia ixx="22.8" ixy="0" ixz="0" iyy="22.8" iyz="0" izz="35.1"/>
    </inertial>
    <collision>
      <!-- cylinder r 0.53 l 0.5 (16-sided prism) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/wheel_front_left_0.obj"/></geometry>
    </collision>
  </link>
  <link name="wheel_front_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="250"/>
      <inertia ixx="22.8" ixy="0" ixz="0" iyy="22.8" iyz="0" izz="35.1"/>
    </inertial>
    <collision>
      <!-- cylinder r 0.53 l 0.5 (16-sided prism) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/wheel_front_right_0.obj"/></geometry>
    </collision>
  </link>
  <link name="wheel_rear_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="250"/>
      <inertia ixx="22.8" ixy="0" ixz="0" iyy="22.8" iyz="0" izz="35.1"/>
    </inertial>
    <collision>
      <!-- cylinder r 0.53 l 0.5 (16-sided prism) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/wheel_rear_left_0.obj"/></geometry>
    </collision>
  </link>
  <link name="wheel_rear_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="250"/>
      <inertia ixx="22.8" ixy="0" ixz="0" iyy="22.8" iyz="0" izz="35.1"/>
    </inertial>
    <collision>
      <!-- cylinder r 0.53 l 0.5 (16-sided prism) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/wheel_rear_right_0.obj"/></geometry>
    </collision>
  </link>
  <link name="cabin">
    <inertial>
      <origin xyz="-0.5 0 0.675" rpy="0 0 0"/>
      <mass value="3500"/>
      <inertia ixx="1622.4" ixy="0" ixz="0" iyy="1622.4" iyz="0" izz="2333.3"/>
    </inertial>
    <collision>
      <!-- box 2 x 2 x 1.25 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/cabin_0.obj"/></geometry>
    </collision>
  </link>
  <link name="boom">
    <inertial>
      <origin xyz="1.4 0 0" rpy="0 0 0"/>
      <mass value="700"/>
      <inertia ixx="14.6" ixy="0" ixz="0" iyy="602.6" iyz="0" izz="606.7"/>
    </inertial>
    <collision>
      <!-- box 3.2 x 0.4 x 0.3 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/boom_0.obj"/></geometry>
    </collision>
  </link>
  <link name="dipper">
    <inertial>
      <origin xyz="0.325 -0.625 0" rpy="0 0 0"/>
      <mass value="350"/>
      <inertia ixx="93.1" ixy="0" ixz="0" iyy="9.7" iyz="0" izz="95.2"/>
    </inertial>
    <collision>
      <!-- box 0.45 x 1.75 x 0.36 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/dipper_0.obj"/></geometry>
    </collision>
  </link>
  <link name="telescope">
    <inertial>
      <origin xyz="0 0 -0.275" rpy="0 0 0"/>
      <mass value="220"/>
      <inertia ixx="40.2" ixy="0" ixz="0" iyy="40.2" iyz="0" izz="3.3"/>
    </inertial>
    <collision>
      <!-- box 0.3 x 0.3 x 1.45 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/telescope_0.obj"/></geometry>
    </collision>
  </link>
  <link name="shovel">
    <inertial>
      <origin xyz="0.35 -0.3 0" rpy="0 0 0"/>
      <mass value="420"/>
      <inertia ixx="63.4" ixy="0" ixz="0" iyy="70" iyz="0" izz="63.4"/>
    </inertial>
    <collision>
      <!-- vertices -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="m545_meshes/shovel_0.obj"/></geometry>
    </collision>
  </link>
  <joint name="leg_front_left_mount" type="fixed">
    <parent link="chassis"/>
    <child link="leg_front_left"/>
    <origin xyz="0.55 0.85 0.1335" rpy="0 0.2835 0.262"/>
  </joint>
  <joint name="leg_front_right_mount" type="fixed">
    <parent link="chassis"/>
    <child link="leg_front_right"/>
    <origin xyz="0.55 -0.85 0.1335" rpy="0 0.2835 -0.262"/>
  </joint>
  <joint name="leg_rear_left_mount" type="fixed">
    <parent link="chassis"/>
    <child link="leg_rear_left"/>
    <origin xyz="-0.64 0.755 0.06" rpy="0 0.4595 2.618"/>
  </joint>
  <joint name="leg_rear_right_mount" type="fixed">
    <parent link="chassis"/>
    <child link="leg_rear_right"/>
    <origin xyz="-0.64 -0.755 0.06" rpy="0 0.4595 -2.618"/>
  </joint>
  <joint name="wheel_front_left_mount" type="fixed">
    <parent link="leg_front_left"/>
    <child link="wheel_front_left"/>
    <origin xyz="1.9788 0 0" rpy="-1.4955 -0.2736 -0.2723"/>
  </joint>
  <joint name="wheel_front_right_mount" type="fixed">
    <parent link="leg_front_right"/>
    <child link="wheel_front_right"/>
    <origin xyz="1.9788 0 0" rpy="-1.6461 -0.2736 0.2723"/>
  </joint>
  <joint name="wheel_rear_left_mount" type="fixed">
    <parent link="leg_rear_left"/>
    <child link="wheel_rear_left"/>
    <origin xyz="1.0822 0 0" rpy="-1.3282 0.3942 -2.5693"/>
  </joint>
  <joint name="wheel_rear_right_mount" type="fixed">
    <parent link="leg_rear_right"/>
    <child link="wheel_rear_right"/>
    <origin xyz="1.0822 0 0" rpy="-1.8134 0.3942 2.5693"/>
  </joint>
  <joint name="cabin_turn" type="revolute">
    <parent link="chassis"/>
    <child link="cabin"/>
    <origin xyz="0 0 0.444" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" effort="80000" velocity="0"/>
    <dynamics damping="5000"/>
  </joint>
  <joint name="boom" type="revolute">
    <parent link="cabin"/>
    <child link="boom"/>
    <origin xyz="0.698 -0.28 0.633" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="1.28" effort="240000" velocity="0"/>
    <dynamics damping="20000"/>
  </joint>
  <joint name="dipper" type="revolute">
    <parent link="boom"/>
    <child link="dipper"/>
    <origin xyz="2.85 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1" upper="1.0086" effort="150000" velocity="0"/>
    <dynamics damping="10000"/>
  </joint>
  <joint name="telescope" type="prismatic">
    <parent link="dipper"/>
    <child link="telescope"/>
    <origin xyz="0.336 -1.47 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.031" upper="1.769" effort="120000" velocity="0"/>
    <dynamics damping="5000"/>
  </joint>
  <joint name="shovel" type="revolute">
    <parent link="telescope"/>
    <child link="shovel"/>
    <origin xyz="0.03 0 0.53" rpy="-1.5708 0.14 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.295" upper="0.6417" effort="90000" velocity="0"/>
    <dynamics damping="3000"/>
  </joint>
</robot>
