#pragma once
// Robots written for the tests, shared by the suites that need them.

namespace apverify::test {

// A tree on a pedestal welded to the base at a tilted, shifted pose (a fixed
// base that is not the world frame): a turntable carrying two arms, one on a
// revolute joint with two bodies welded to it in a row, one on a prismatic
// joint tilted in space, so that M couples the turn with both arms and not
// the arms with each other. The turret's inertia is not diagonal, nor is the
// arm's once the tilted welded bodies are merged into it (the recursive
// algorithms then turn those bodies' frames onto their principal axes).
inline const char* kTree = R"(name: tree
gravity: [0, 0, -9.81]
bodies:
  - {name: base, mass: 10, com: [0, 0, 0], inertia: {ixx: 1, iyy: 1, izz: 1}}
  - {name: pedestal, mass: 50, com: [0, 0, 0.3], inertia: {ixx: 4, iyy: 4, izz: 2}}
  - {name: turret, mass: 30, com: [0.1, 0, 0.2],
     inertia: {ixx: 2, iyy: 3, izz: 2.5, ixy: 0.3, ixz: -0.2, iyz: 0.1}}
  - {name: arm_a, mass: 12, com: [0.6, 0.05, 0], inertia: {ixx: 0.2, iyy: 1.1, izz: 1.2}}
  - {name: tip_a, mass: 3, com: [0.1, 0, 0.05], inertia: {ixx: 0.02, iyy: 0.03, izz: 0.03}}
  - {name: arm_b, mass: 8, com: [0, 0, 0.4], inertia: {ixx: 0.5, iyy: 0.5, izz: 0.1}}
  - {name: nub, mass: 1.5, com: [0, 0.05, 0], inertia: {ixx: 0.01, iyy: 0.02, izz: 0.01}}
joints:
  - {name: mount, type: fixed, parent: base, child: pedestal, xyz: [0.5, -0.2, 0.8],
     rpy: [0.2, -0.3, 0.7]}
  - {name: turn, type: revolute, parent: pedestal, child: turret, axis: [0, 0, 1], lower: -3,
     upper: 3, effort: 500}
  - {name: lift, type: revolute, parent: turret, child: arm_a, xyz: [0.2, 0.1, 0.5],
     rpy: [0.1, 0, 0.3], axis: [0, 1, 0], lower: -2, upper: 2, effort: 300}
  - {name: weld, type: fixed, parent: arm_a, child: tip_a, xyz: [1.2, 0, 0], rpy: [0, 0.5, 0]}
  - {name: weld_2, type: fixed, parent: tip_a, child: nub, xyz: [0.2, 0, 0.1], rpy: [0.3, 0, -0.4]}
  - {name: slide, type: prismatic, parent: turret, child: arm_b, xyz: [-0.3, 0, 0.4],
     rpy: [0.4, -0.2, 0], axis: [0.6, 0, 0.8], lower: -0.5, upper: 0.5, effort: 200}
)";

}  // namespace apverify::test
