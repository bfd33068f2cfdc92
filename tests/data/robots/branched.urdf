<?xml version="1.0"?>
<!-- A branched tree for tframe's tests: general origins (xyz and rpy) and axes (not unit,
     not along a coordinate axis), revolute, prismatic, continuous, fixed and mimic joints,
     listed out of order (children before parents, links after joints). -->
<robot name="branched">
  <joint name="finger_right" type="prismatic">
    <parent link="palm"/><child link="finger_r"/>
    <origin xyz="0.02 -0.01 0.05" rpy="0.1 -0.2 0.3"/>
    <axis xyz="0 -2 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
    <mimic joint="finger_left" multiplier="-1.5" offset="0.01"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="forearm"/><child link="palm"/>
    <origin xyz="0.3 0.05 -0.02" rpy="-0.4 0.25 1.1"/>
    <axis xyz="0.3 -0.5 0.8"/>
  </joint>
  <joint name="finger_left" type="prismatic">
    <parent link="palm"/><child link="finger_l"/>
    <origin xyz="0.02 0.01 0.05" rpy="0 0 0.2"/>
    <axis xyz="0.1 1 0.05"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.05 0.1 -0.3"/>
    <axis xyz="1 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="base"/><child link="mast"/>
    <origin xyz="-0.2 0.3 1.1" rpy="0.3 -0.6 2.0"/>
  </joint>
  <joint name="camera_optical" type="fixed">
    <parent link="mast"/><child link="camera"/>
    <origin xyz="0.05 0 0.02" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <joint name="pan" type="revolute">
    <parent link="mast"/><child link="pan_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="2"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="carriage"/><child link="upper"/>
    <origin xyz="0 0.1 0.3" rpy="0.7 0.2 -0.1"/>
    <axis xyz="1 2 3"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="elbow_fixed_offset" type="fixed">
    <parent link="upper"/><child link="elbow_mount"/>
    <origin xyz="0.4 0 -0.05" rpy="0 0.5 0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="elbow_mount"/><child link="forearm"/>
    <origin xyz="0.05 0.02 0" rpy="1.2 -0.3 0.4"/>
    <axis xyz="-1 0.2 0.1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="finger_r"/>
  <link name="finger_l"/>
  <link name="palm"/>
  <link name="forearm"/>
  <link name="camera"/>
  <link name="pan_link"/>
  <link name="elbow_mount"/>
  <link name="upper"/>
  <link name="mast"/>
  <link name="carriage"/>
  <link name="base"/>
</robot>
