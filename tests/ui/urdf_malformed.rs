// Malformed XML: the error is at the path and names the file's line.

dyngen_macros::dynamics! {
    robot Arm { urdf: "urdf/malformed.urdf" }
}

fn main() {}
