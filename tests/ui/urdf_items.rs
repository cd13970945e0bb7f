// A URDF robot takes no DH table; the URDF items need a file; the physical checks
// apply to the file's inertias.

dyngen_macros::dynamics! {
    robot Both {
        urdf: "urdf/arm.urdf",
        joints: [revolute { theta: q1, d: 0, a: 1, alpha: 0 }],
    }
}

dyngen_macros::dynamics! {
    robot NoFile {
        joints: [revolute { theta: q1, d: 0, a: 1, alpha: 0 }],
        lock: { elbow: 0 },
    }
}

dyngen_macros::dynamics! {
    robot Triangle { urdf: "urdf/triangle.urdf" }
}

dyngen_macros::dynamics! {
    robot Snap { urdf: "urdf/arm.urdf", snap: 1 }
}

fn main() {}
