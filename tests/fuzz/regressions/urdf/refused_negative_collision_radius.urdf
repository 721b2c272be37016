<robot name="r">
<link name="a"/>
<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial><collision><geometry><cylinder radius="-0.1" length="0.5"/></geometry></collision></link>
<joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit effort="10" velocity="1"/></joint>
</robot>
