<robot name="r">
<link name="a"/>
<link name="b"><inertial><mass value="1"/><inertia ixx="1e300" ixy="0" ixz="0" iyy="1e300" iyz="0" izz="1e300"/></inertial></link>
<joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
</robot>
