<?xml version="1.0"?>
<!-- The README's URDF bundle example: one link, its mesh beside it in meshes/, in
     millimetres (hence the scale), with the mass and centre of mass a search needs. -->
<robot name="gripper_part">
  <link name="body">
    <inertial>
      <origin xyz="0.01 0.01 0.01"/>
      <mass value="0.06"/>
      <inertia ixx="4e-6" ixy="0" ixz="0" iyy="4e-6" iyz="0" izz="4e-6"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/body.stl" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/body.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
</robot>
