<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>frep</name>
  <description>Parametric F-rep parts (ball bearings, gears, racks, springs, chains, sprockets,
    rivets, bolts, nuts, a corkscrew) and formula shapes, built by the frep C++ library.</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="frep@example.org">frep developers</maintainer>
  <license file="LICENSE">MIT</license>
  <url type="repository" branch="main">https://example.org/frep</url>
  <icon>freecad/frep/icons/frep.svg</icon>
  <content>
    <workbench>
      <classname>FrepWorkbench</classname>
      <subdirectory>./</subdirectory>
      <freecadmin>0.20.0</freecadmin>
      <pythonmin>3.11</pythonmin>
      <tag>parts</tag>
      <tag>gears</tag>
      <tag>implicit</tag>
    </workbench>
  </content>
</package>
