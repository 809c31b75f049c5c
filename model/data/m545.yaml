# Menzi Muck M545 walking excavator ("HEAP"), the built-in robot of apverify.
#
# Frames: x forward, y left, z up; metres, kilograms, radians, seconds.
# The base frame (body "chassis") sits on the slewing ring's axis, about
# 0.95 m above the ground (public data on the machine: base height 0.95 m).
#
# Sources of the numbers:
#  [K] kinematics of a public URDF derived from the M545 description
#      package: joint origins, axes and position limits of the arm, and the
#      leg mounting points.
#  [S] stance: one fixed digging stance chosen for this model (the legs
#      spread forward and back), so that the space between the front legs is
#      a narrow passage the shovel can just enter.
#  [M] mass estimates for a machine of about 12 t (no authoritative public
#      figures): upper carriage 3-4 t, boom 500-900 kg, dipper 250-450 kg,
#      telescope 150-300 kg, shovel with tool 300-500 kg; the undercarriage
#      makes up the rest.
#  [I] inertia of a solid box (or cylinder) of the body's collision extents
#      and mass, about its centre: I_xx = m (b^2 + c^2) / 12, ...
#  [A] actuator limits: cylinder force F = p A at 30-35 MPa and 100-120 mm
#      bore, 240-400 kN, times an estimated lever arm; slew torque "tens of
#      kNm". Damping: estimated hydraulic losses. Both estimates.
#  [G] collision pieces: boxes and prisms of the approximate shapes, sized
#      from the kinematics and the machine's published dimensions (wheel
#      about 1.0-1.1 m in diameter and 0.5 m wide: estimate).
name: m545
gravity: [0, 0, -9.81]

bodies:
  # ---- fixed base: chassis, four legs, four wheels -------------------------
  - name: chassis                  # [M] 4.3 t, [I] box 2.1 x 1.3 x 0.65
    mass: 4300
    com: [-0.05, 0, 0.075]
    inertia: {ixx: 757.0, iyy: 1731.6, izz: 2185.8}
    collision:
      - box: {size: [2.1, 1.3, 0.65]}
        xyz: [-0.05, 0, 0.075]
  - name: leg_front_left           # [M] 300 kg stabilizer with steering, [I] box
    mass: 300
    com: [0.9894, 0, 0]
    inertia: {ixx: 4.5, iyy: 100.3, izz: 100.3}
    collision:
      - box: {size: [1.9788, 0.3, 0.3]}
        xyz: [0.9894, 0, 0]
  - name: leg_front_right
    mass: 300
    com: [0.9894, 0, 0]
    inertia: {ixx: 4.5, iyy: 100.3, izz: 100.3}
    collision:
      - box: {size: [1.9788, 0.3, 0.3]}
        xyz: [0.9894, 0, 0]
  - name: leg_rear_left            # [M] 300 kg swivel link, [I] box
    mass: 300
    com: [0.5411, 0, 0]
    inertia: {ixx: 4.5, iyy: 31.5, izz: 31.5}
    collision:
      - box: {size: [1.0822, 0.3, 0.3]}
        xyz: [0.5411, 0, 0]
  - name: leg_rear_right
    mass: 300
    com: [0.5411, 0, 0]
    inertia: {ixx: 4.5, iyy: 31.5, izz: 31.5}
    collision:
      - box: {size: [1.0822, 0.3, 0.3]}
        xyz: [0.5411, 0, 0]
  - name: wheel_front_left         # [M] 250 kg, [I] cylinder r 0.53, width 0.5
    mass: 250
    com: [0, 0, 0]
    inertia: {ixx: 22.8, iyy: 22.8, izz: 35.1}
    collision:
      - cylinder: {radius: 0.53, length: 0.5, sides: 16}
  - name: wheel_front_right
    mass: 250
    com: [0, 0, 0]
    inertia: {ixx: 22.8, iyy: 22.8, izz: 35.1}
    collision:
      - cylinder: {radius: 0.53, length: 0.5, sides: 16}
  - name: wheel_rear_left
    mass: 250
    com: [0, 0, 0]
    inertia: {ixx: 22.8, iyy: 22.8, izz: 35.1}
    collision:
      - cylinder: {radius: 0.53, length: 0.5, sides: 16}
  - name: wheel_rear_right
    mass: 250
    com: [0, 0, 0]
    inertia: {ixx: 22.8, iyy: 22.8, izz: 35.1}
    collision:
      - cylinder: {radius: 0.53, length: 0.5, sides: 16}

  # ---- the arm: cabin turn, boom, dipper, telescope, shovel ----------------
  - name: cabin                    # [M] 3.5 t upper carriage, [I] box 2.0 x 2.0 x 1.25
    mass: 3500
    com: [-0.5, 0, 0.675]
    inertia: {ixx: 1622.4, iyy: 1622.4, izz: 2333.3}
    collision:
      - box: {size: [2.0, 2.0, 1.25]}
        xyz: [-0.5, 0, 0.675]
  - name: boom                     # [M] 700 kg, [I] box 3.2 x 0.4 x 0.3; 2.85 m long [K]
    mass: 700
    com: [1.4, 0, 0]
    inertia: {ixx: 14.6, iyy: 602.6, izz: 606.7}
    collision:
      - box: {size: [3.2, 0.4, 0.3]}
        xyz: [1.4, 0, 0]
  - name: dipper                   # [M] 350 kg, [I] box 0.45 x 1.75 x 0.36
    mass: 350
    com: [0.325, -0.625, 0]
    inertia: {ixx: 93.1, iyy: 9.7, izz: 95.2}
    collision:
      - box: {size: [0.45, 1.75, 0.36]}
        xyz: [0.325, -0.625, 0]
  - name: telescope                # [M] 220 kg, [I] box 0.3 x 0.3 x 1.45; slides along z
    mass: 220
    com: [0, 0, -0.275]
    inertia: {ixx: 40.2, iyy: 40.2, izz: 3.3}
    collision:
      - box: {size: [0.3, 0.3, 1.45]}
        xyz: [0, 0, -0.275]
  - name: shovel                   # [M] 420 kg with tool, [I] box 1.0 x 0.9 x 1.0; 1.0 m wide
    mass: 420
    com: [0.35, -0.3, 0]
    inertia: {ixx: 63.4, iyy: 70.0, izz: 63.4}
    collision:
      # The bucket's side profile, extruded across its 1.0 m width (z).
      - vertices:
          - [-0.15, 0.15, -0.5]
          - [0.80, 0.10, -0.5]
          - [0.90, -0.60, -0.5]
          - [0.30, -0.80, -0.5]
          - [-0.15, -0.45, -0.5]
          - [-0.15, 0.15, 0.5]
          - [0.80, 0.10, 0.5]
          - [0.90, -0.60, 0.5]
          - [0.30, -0.80, 0.5]
          - [-0.15, -0.45, 0.5]

joints:
  # ---- stance [S]: leg mounting points [K], leg directions chosen ----------
  - {name: leg_front_left_mount, type: fixed, parent: chassis, child: leg_front_left,
     xyz: [0.55, 0.85, 0.1335], rpy: [0, 0.2835, 0.2620]}
  - {name: leg_front_right_mount, type: fixed, parent: chassis, child: leg_front_right,
     xyz: [0.55, -0.85, 0.1335], rpy: [0, 0.2835, -0.2620]}
  - {name: leg_rear_left_mount, type: fixed, parent: chassis, child: leg_rear_left,
     xyz: [-0.64, 0.755, 0.06], rpy: [0, 0.4595, 2.6180]}
  - {name: leg_rear_right_mount, type: fixed, parent: chassis, child: leg_rear_right,
     xyz: [-0.64, -0.755, 0.06], rpy: [0, 0.4595, -2.6180]}
  # Wheel hubs at the legs' ends, wheel axes along the world y axis, the
  # wheels standing on the ground (hub 0.53 m above it).
  - {name: wheel_front_left_mount, type: fixed, parent: leg_front_left, child: wheel_front_left,
     xyz: [1.9788, 0, 0], rpy: [-1.4955, -0.2736, -0.2723]}
  - {name: wheel_front_right_mount, type: fixed, parent: leg_front_right, child: wheel_front_right,
     xyz: [1.9788, 0, 0], rpy: [-1.6461, -0.2736, 0.2723]}
  - {name: wheel_rear_left_mount, type: fixed, parent: leg_rear_left, child: wheel_rear_left,
     xyz: [1.0822, 0, 0], rpy: [-1.3282, 0.3942, -2.5693]}
  - {name: wheel_rear_right_mount, type: fixed, parent: leg_rear_right, child: wheel_rear_right,
     xyz: [1.0822, 0, 0], rpy: [-1.8134, 0.3942, 2.5693]}

  # ---- the arm [K]; effort and damping [A] --------------------------------
  - name: cabin_turn               # continuous on the machine; one turn either way here
    type: revolute
    parent: chassis
    child: cabin
    xyz: [0, 0, 0.444]
    axis: [0, 0, 1]
    lower: -3.1416
    upper: 3.1416
    effort: 80000                  # [N m] slew drive, "tens of kNm"
    damping: 5000                  # [N m s/rad]
  - name: boom
    type: revolute
    parent: cabin
    child: boom
    xyz: [0.698, -0.28, 0.633]
    rpy: [1.5708, 0, 0]
    axis: [0, 0, 1]
    lower: -0.1
    upper: 1.28
    effort: 240000                 # [N m] 300 kN cylinder x 0.8 m lever
    damping: 20000
  - name: dipper
    type: revolute
    parent: boom
    child: dipper
    xyz: [2.85, 0, 0]
    axis: [0, 0, 1]
    lower: -1.1
    upper: 1.0086
    effort: 150000                 # [N m] 300 kN x 0.5 m
    damping: 10000
  - name: telescope
    type: prismatic
    parent: dipper
    child: telescope
    xyz: [0.336, -1.47, 0]
    rpy: [1.5708, 0, 0]
    axis: [0, 0, 1]
    lower: -0.031
    upper: 1.769
    effort: 120000                 # [N] telescope cylinder
    damping: 5000                  # [N s/m]
  - name: shovel
    type: revolute
    parent: telescope
    child: shovel
    xyz: [0.03, 0, 0.53]
    rpy: [-1.5708, 0.14, 0]
    axis: [0, 0, 1]
    lower: -2.295
    upper: 0.6417
    effort: 90000                  # [N m] 250 kN x 0.36 m
    damping: 3000

disable_collisions:
  # The cabin turns in a plane above the undercarriage: its clearance to the
  # legs and wheels is fixed by construction and never small.
  - {a: cabin, b: leg_front_left, reason: never close}
  - {a: cabin, b: leg_front_right, reason: never close}
  - {a: cabin, b: leg_rear_left, reason: never close}
  - {a: cabin, b: leg_rear_right, reason: never close}
  - {a: cabin, b: wheel_front_left, reason: never close}
  - {a: cabin, b: wheel_front_right, reason: never close}
  - {a: cabin, b: wheel_rear_left, reason: never close}
  - {a: cabin, b: wheel_rear_right, reason: never close}
  # The boom's root stays high above the undercarriage at every angle.
  - {a: boom, b: chassis, reason: never close}
  - {a: boom, b: leg_rear_left, reason: never close}
  - {a: boom, b: leg_rear_right, reason: never close}
  - {a: boom, b: wheel_rear_left, reason: never close}
  - {a: boom, b: wheel_rear_right, reason: never close}
  # The boom's lower limit keeps it above the front legs and wheels: its root
  # is always 0.5-0.6 m above them (sampled with 'apverify model pairs
  # --sample'), within d0 but never closer.
  - {a: boom, b: leg_front_left, reason: never closer than 0.5 m}
  - {a: boom, b: leg_front_right, reason: never closer than 0.5 m}
  - {a: boom, b: wheel_front_left, reason: never closer than 0.5 m}
  - {a: boom, b: wheel_front_right, reason: never closer than 0.5 m}
  # The telescope slides inside the dipper.
  - {a: telescope, b: boom, reason: always close (nested beams)}
  # The shovel's joint limits keep it off the dipper; at a retracted
  # telescope the two are always within a potential's range.
  - {a: shovel, b: dipper, reason: kept apart by joint limits}
