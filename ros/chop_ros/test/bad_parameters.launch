<!-- Three nodes, each with a ~robot_servers that does not fit its problem; each should
     stop at start (test_bad_parameters.py). -->
<launch>
  <arg name="examples" default="$(env CHOP_SOURCE_DIR)/examples"/>
  <node pkg="chop_ros" type="chop_ros" name="unknown_robot" output="screen">
    <param name="domain" value="$(arg examples)/carehome/domain.jshop"/>
    <param name="problem" value="$(arg examples)/carehome/problem.jshop"/>
    <rosparam param="robot_servers">{r1: /a, r9: /b}</rosparam>
  </node>
  <node pkg="chop_ros" type="chop_ros" name="no_robots" output="screen">
    <param name="domain" value="$(arg examples)/home-dynamic/domain.jshop"/>
    <param name="problem" value="$(arg examples)/home-dynamic/problem.jshop"/>
    <rosparam param="robot_servers">{r1: /a}</rosparam>
  </node>
  <node pkg="chop_ros" type="chop_ros" name="not_a_dictionary" output="screen">
    <param name="domain" value="$(arg examples)/carehome/domain.jshop"/>
    <param name="problem" value="$(arg examples)/carehome/problem.jshop"/>
    <rosparam param="robot_servers">[/a, /b]</rosparam>
  </node>
</launch>
