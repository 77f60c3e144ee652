<?xml version="1.0"?>
<package format="3">
  <name>sah_metres_meshes</name>
  <version>0.1.0</version>
  <description>Prehensile test hand: the SAH in metres with mesh collision geometry.</description>
  <maintainer email="none@example.org">Prehensile</maintainer>
  <license>MIT</license>
</package>
