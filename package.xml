<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>CAGD</name>
  <description>Computer-aided geometric design for FreeCAD: Bézier and B-spline curves and surfaces, curvature combs and more, computed by a numpy kernel and cross-checked against OpenCASCADE.</description>
  <version>0.1.0</version>
  <date>2026-12-12</date>
  <maintainer email="cagd-workbench@users.noreply.github.com">CAGD Workbench developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <url type="repository" branch="main">https://github.com/cagd-workbench/cagd-workbench</url>
  <url type="bugtracker">https://github.com/cagd-workbench/cagd-workbench/issues</url>
  <url type="readme">https://github.com/cagd-workbench/cagd-workbench/blob/main/README.md</url>
  <url type="documentation">https://github.com/cagd-workbench/cagd-workbench/tree/main/docs</url>
  <icon>resources/icons/CAGD_Workbench.svg</icon>
  <freecadmin>0.20.0</freecadmin>
  <depend>numpy</depend>
  <tag>CAGD</tag>
  <tag>Bezier</tag>
  <tag>B-spline</tag>
  <tag>NURBS</tag>
  <tag>curvature</tag>

  <content>
    <workbench>
      <name>CAGD</name>
      <classname>CagdWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/CAGD_Workbench.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <depend>numpy</depend>
    </workbench>
  </content>
</package>
