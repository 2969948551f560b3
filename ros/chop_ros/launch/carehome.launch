<!-- The care-home fleet as ROS nodes: chop_ros on examples/carehome (three robots) and
     one skill server per robot, each sleeping an action's duration times time_scale
     seconds. ~robot_servers maps each robot to its Execute action server; a robot left
     out of it gets /ROBOT/execute.
     roslaunch chop_ros carehome.launch [time_scale:=0.5]
     ros/chop_ros/scripts/request.py "(emergency_fall anna)"   (after the change below)
     rostopic pub -1 /world chop_msgs/WorldChange "{add: ['(on-floor anna)']}" -->
<launch>
  <arg name="example" default="$(find chop_ros)/../../examples/carehome"/>
  <arg name="time_scale" default="0.5"/>
  <node pkg="chop_ros" type="chop_ros" name="chop_ros" output="screen" required="true">
    <param name="domain" value="$(arg example)/domain.jshop"/>
    <param name="problem" value="$(arg example)/problem.jshop"/>
    <param name="priorities" value="$(arg example)/carehome.priorities"/>
    <param name="durations" value="$(arg example)/carehome.durations"/>
    <param name="time_unit" value="$(arg time_scale)"/>
    <param name="execute_timeout" value="10"/>
    <rosparam param="robot_servers">{r1: /r1/execute, r2: /r2/execute, r3: /r3/execute}</rosparam>
  </node>
  <node pkg="chop_ros" type="skill_server.py" name="skills_r1" output="screen">
    <param name="server" value="/r1/execute"/>
    <param name="robot" value="r1"/>
    <param name="time_scale" value="$(arg time_scale)"/>
  </node>
  <node pkg="chop_ros" type="skill_server.py" name="skills_r2" output="screen">
    <param name="server" value="/r2/execute"/>
    <param name="robot" value="r2"/>
    <param name="time_scale" value="$(arg time_scale)"/>
  </node>
  <node pkg="chop_ros" type="skill_server.py" name="skills_r3" output="screen">
    <param name="server" value="/r3/execute"/>
    <param name="robot" value="r3"/>
    <param name="time_scale" value="$(arg time_scale)"/>
  </node>
</launch>
