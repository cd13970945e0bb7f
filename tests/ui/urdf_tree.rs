// A file that is not one tree (two root links), and a zero joint axis.

dyngen_macros::dynamics! {
    robot Two { urdf: "urdf/two_roots.urdf" }
}

dyngen_macros::dynamics! {
    robot Zero { urdf: "urdf/zero_axis.urdf" }
}

fn main() {}
