// A URDF file that is not there: the error is at the path.

dyngen_macros::dynamics! {
    robot Arm { urdf: "urdf/no_such_arm.urdf" }
}

fn main() {}
