<robot name="r">
<link name="a"/>
<link name="b"><inertial><mass value="1"/><inertia ixx="nan" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
</robot>
