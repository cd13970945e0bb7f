// Division by a constant expression that is zero.

dyngen_macros::dynamics! {
    robot Arm {
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
            revolute { theta: q2, d: 0, a: l2/(0.5 - 1/2), alpha: 0 },
        ],
    }
}

fn main() {}
