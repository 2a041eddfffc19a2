<?xml version="1.0"?>
<package format="2">
  <name>cc_drake</name>
  <version>0.1.0</version>
  <description>Models of the cc-drake TriFinger scene: the TriFinger edu robot, the stage (table and arena wall) and the cube.</description>
  <maintainer email="cc-drake@example.org">cc-drake developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
