// An angle literal where a length belongs: `d` of a revolute joint, `a`, `com`, `trans`
// (otherwise `d: 90deg` would be taken as 1.5708 m).

dyngen_macros::dynamics! {
    robot Arm {
        base: [trans(0, 0, 30deg)],
        joints: [
            revolute { theta: q1, d: 90deg, a: l1, alpha: 0 },
            prismatic { theta: 0.3rad, d: q2, a: pi/2, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [0.3rad, 0, 0] },
            { mass: m2 },
        ],
    }
}

fn main() {}
