<?xml version="1.0"?>
<!-- A two-link planar chain written awkwardly on purpose (tests/test_urdf_import.cpp derives its
     mass matrix by hand): joint offsets out of the plane, a rolled joint frame (rpy pi about x, so
     the hip's axis 0 -1 0 is the plane's +y), a pitched knee frame whose axis ends up along -y
     (the knee's angle is minus the URDF's), inertial frames rotated about z and x with
     off-diagonal tensors, a sensor on a roll joint that the test locks, and a tool on a fixed
     joint carrying the foot's collision sphere. -->
<robot name="offset_chain">
  <link name="base">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="camera"/>
  <joint name="camera_mount" type="fixed">
    <parent link="base"/>
    <child link="camera"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 1.0"/>
  </joint>
  <joint name="hip" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0.05 0.02 -0.1" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="2" effort="5" velocity="10"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.1 0 0.03" rpy="0 0 0.4"/>
      <mass value="1.2"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0.001" ixz="0.002" iyz="0.003"/>
    </inertial>
  </link>
  <joint name="sensor_roll" type="revolute">
    <parent link="upper"/>
    <child link="sensor"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="sensor">
    <inertial>
      <origin xyz="0 0.05 0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="knee" type="revolute">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0.3 0.01 0.02" rpy="0 0.25 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" effort="3" velocity="20"/>
  </joint>
  <link name="lower">
    <inertial>
      <origin xyz="0.15 0 0.01" rpy="0.3 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" iyy="0.005" izz="0.006" ixy="0" ixz="0.0005" iyz="0.0007"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="lower"/>
    <child link="tool"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
