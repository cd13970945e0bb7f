// `derivatives` takes `true` or `false`.

dyngen_macros::dynamics! {
    robot Arm {
        derivatives: yes,
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
        ],
    }
}

fn main() {}
