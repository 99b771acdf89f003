<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>IBL</name>
  <description>Light the model in the 3D view from a real HDR light probe (or a sky for the site's date and place) and render it in seconds, with soft shadows from all of the probe's light: libibl's image-based lighting.</description>
  <version>0.1.0</version>
  <date>2026-12-17</date>
  <maintainer email="">libibl developers</maintainer>
  <!-- libibl has no licence chosen yet: SPDX's "no assertion" until it has. -->
  <license>NOASSERTION</license>
  <icon>icons/ibl_workbench.svg</icon>
  <content>
    <workbench>
      <name>IBL</name>
      <classname>IBLWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>icons/ibl_workbench.svg</icon>
      <freecadmin>0.20</freecadmin>
      <pythonmin>3.8</pythonmin>
      <tag>rendering</tag>
      <tag>lighting</tag>
      <tag>architecture</tag>
    </workbench>
  </content>
</package>
