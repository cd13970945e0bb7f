<robot name="two">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="c"/><axis xyz="0 0 1"/>
  </joint>
</robot>
