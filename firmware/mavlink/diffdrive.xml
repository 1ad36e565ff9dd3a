<?xml version="1.0"?>
<!-- The diffdrive robot's MAVLink 2 dialect: the minimal dialect (HEARTBEAT) plus the few
     common.xml messages and enum entries the firmware speaks, each with common's id and
     fields in common's order, so that the wire format, the CRC extras and the decoders of
     common (pymavlink, MAVProxy) are those of common. Nothing here is new: the firmware's
     own quantities travel in DEBUG_VECT and NAMED_VALUE_INT. Generated into C by
     tools/gen_mavlink.py (pymavlink's mavgen) into firmware/src/mavlink/. -->
<mavlink>
  <include>minimal.xml</include>
  <version>3</version>
  <dialect>0</dialect>
  <enums>
    <enum name="MAV_CMD">
      <description>The commands the firmware accepts in COMMAND_LONG (values as in common.xml).</description>
      <entry value="16" name="MAV_CMD_NAV_WAYPOINT" hasLocation="true" isDestination="true">
        <description>Drive to a point: the goal, in the local frame (x north, y east of the start pose).</description>
        <param index="1" label="Hold" units="s" minValue="0">Hold time.</param>
        <param index="2" label="Accept Radius" units="m" minValue="0">Acceptance radius.</param>
        <param index="3" label="Pass Radius" units="m">Pass radius.</param>
        <param index="4" label="Yaw" units="deg">Heading at the goal (NaN: none).</param>
        <param index="5" label="Latitude">Goal x (local north) [m].</param>
        <param index="6" label="Longitude">Goal y (local east) [m].</param>
        <param index="7" label="Altitude" units="m">Altitude.</param>
      </entry>
      <entry value="400" name="MAV_CMD_COMPONENT_ARM_DISARM" hasLocation="false" isDestination="false">
        <description>Start (arm) or stop (disarm) driving.</description>
        <param index="1" label="Arm" minValue="0" maxValue="1" increment="1">0: stop, 1: start.</param>
        <param index="2" label="Force">0: as safety allows.</param>
      </entry>
    </enum>
    <enum name="MAV_RESULT">
      <description>The outcome of a command (values as in common.xml).</description>
      <entry value="0" name="MAV_RESULT_ACCEPTED">
        <description>Accepted and executed.</description>
      </entry>
      <entry value="1" name="MAV_RESULT_TEMPORARILY_REJECTED">
        <description>Valid, but not now.</description>
      </entry>
      <entry value="2" name="MAV_RESULT_DENIED">
        <description>Invalid parameters.</description>
      </entry>
      <entry value="3" name="MAV_RESULT_UNSUPPORTED">
        <description>Unknown command.</description>
      </entry>
      <entry value="4" name="MAV_RESULT_FAILED">
        <description>Executed, but failed.</description>
      </entry>
    </enum>
    <enum name="MAV_PARAM_TYPE">
      <description>Parameter types (values as in common.xml); the firmware's are all REAL32.</description>
      <entry value="9" name="MAV_PARAM_TYPE_REAL32">
        <description>32-bit floating-point.</description>
      </entry>
    </enum>
  </enums>
  <messages>
    <message id="20" name="PARAM_REQUEST_READ">
      <description>Ask for one parameter, by name or by index.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="char[16]" name="param_id">Parameter name (NUL-terminated if shorter than 16)</field>
      <field type="int16_t" name="param_index" invalid="-1">Parameter index; -1: use param_id</field>
    </message>
    <message id="21" name="PARAM_REQUEST_LIST">
      <description>Ask for every parameter.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
    </message>
    <message id="22" name="PARAM_VALUE">
      <description>One parameter's value, its index and how many there are.</description>
      <field type="char[16]" name="param_id">Parameter name (NUL-terminated if shorter than 16)</field>
      <field type="float" name="param_value">Value</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Type</field>
      <field type="uint16_t" name="param_count">Number of parameters</field>
      <field type="uint16_t" name="param_index">Index of this parameter</field>
    </message>
    <message id="23" name="PARAM_SET">
      <description>Set a parameter (answered by PARAM_VALUE with the value now held).</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="char[16]" name="param_id">Parameter name (NUL-terminated if shorter than 16)</field>
      <field type="float" name="param_value">Value</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Type</field>
    </message>
    <message id="30" name="ATTITUDE">
      <description>Attitude: the robot's heading as yaw (NED: clockwise from x).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot</field>
      <field type="float" name="roll" units="rad">Roll</field>
      <field type="float" name="pitch" units="rad">Pitch</field>
      <field type="float" name="yaw" units="rad">Yaw</field>
      <field type="float" name="rollspeed" units="rad/s">Roll rate</field>
      <field type="float" name="pitchspeed" units="rad/s">Pitch rate</field>
      <field type="float" name="yawspeed" units="rad/s">Yaw rate</field>
    </message>
    <message id="32" name="LOCAL_POSITION_NED">
      <description>Position and velocity in the local NED frame (from the odometry).</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot</field>
      <field type="float" name="x" units="m">X (north)</field>
      <field type="float" name="y" units="m">Y (east)</field>
      <field type="float" name="z" units="m">Z (down)</field>
      <field type="float" name="vx" units="m/s">X speed</field>
      <field type="float" name="vy" units="m/s">Y speed</field>
      <field type="float" name="vz" units="m/s">Z speed</field>
    </message>
    <message id="76" name="COMMAND_LONG">
      <description>A command with up to seven parameters.</description>
      <field type="uint8_t" name="target_system">Target system</field>
      <field type="uint8_t" name="target_component">Target component, 0: all</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command</field>
      <field type="uint8_t" name="confirmation">0: first transmission</field>
      <field type="float" name="param1">Parameter 1</field>
      <field type="float" name="param2">Parameter 2</field>
      <field type="float" name="param3">Parameter 3</field>
      <field type="float" name="param4">Parameter 4</field>
      <field type="float" name="param5">Parameter 5</field>
      <field type="float" name="param6">Parameter 6</field>
      <field type="float" name="param7">Parameter 7</field>
    </message>
    <message id="77" name="COMMAND_ACK">
      <description>The outcome of a command.</description>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command</field>
      <field type="uint8_t" name="result" enum="MAV_RESULT">Result</field>
      <extensions/>
      <field type="uint8_t" name="progress">Progress or reason</field>
      <field type="int32_t" name="result_param2">Additional result</field>
      <field type="uint8_t" name="target_system">Requesting system</field>
      <field type="uint8_t" name="target_component">Requesting component</field>
    </message>
    <message id="250" name="DEBUG_VECT">
      <description>A named 3-vector.</description>
      <field type="char[10]" name="name" instance="true">Name</field>
      <field type="uint64_t" name="time_usec" units="us">Time since boot</field>
      <field type="float" name="x">x</field>
      <field type="float" name="y">y</field>
      <field type="float" name="z">z</field>
    </message>
    <message id="252" name="NAMED_VALUE_INT">
      <description>A named integer.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot</field>
      <field type="char[10]" name="name" instance="true">Name</field>
      <field type="int32_t" name="value">Value</field>
    </message>
  </messages>
</mavlink>
