// A joint name that the file does not have: the error is at the name and suggests one.

dyngen_macros::dynamics! {
    robot Arm { urdf: "urdf/arm.urdf", last_joint: elbw }
}

dyngen_macros::dynamics! {
    robot Held { urdf: "urdf/arm.urdf", lock: { "shoulder_joint": 0 } }
}

fn main() {}
