<?xml version="1.0"?>
<!-- The folder is arm_pkg, the package arm_description: found through this manifest. -->
<package format="2">
  <name>arm_description</name>
  <version>0.0.1</version>
  <description>Meshes of the apverify test arm</description>
  <maintainer email="apverify@example.com">apverify</maintainer>
  <license>BSD</license>
</package>
