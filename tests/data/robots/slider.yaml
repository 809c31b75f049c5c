# A 100 kg slider along x (gravity along -z: none along the slide), its
# actuator 1000 N, beside a wall welded to the base; the slider's only
# collision pair is with the wall (the certification tests' hand cases).
name: slider
gravity: [0, 0, -9.81]
bodies:
  - name: base
    mass: 10
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
  - name: wall
    mass: 10
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
    collision:
      - box: {size: [0.1, 1, 1]}
  - name: slider
    mass: 100
    com: [0, 0, 0]
    inertia: {ixx: 1, iyy: 1, izz: 1}
    collision:
      - box: {size: [0.2, 0.2, 0.2]}
joints:
  - {name: weld, type: fixed, parent: base, child: wall, xyz: [-2, 0, 0]}
  - name: slide
    type: prismatic
    parent: base
    child: slider
    axis: [1, 0, 0]
    lower: -1
    upper: 1
    effort: 1000
