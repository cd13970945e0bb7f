//! Arms read from their URDF files (`tests/data/urdf/`, byte-identical to
//! example-robot-data 6.0.0; licences beside them): each link's merged mass, centre of
//! mass and inertia are parameters whose `Default` is the file's values.

use dyngen_macros::dynamics;

dynamics! {
    /// The Universal Robots UR5 from `ur5_robot.urdf` (6R; axes z and y). The file writes
    /// its right angles as `1.57079632679`, which `snap: 1e-9` makes exact (a change of
    /// 5·10⁻¹² rad per angle; without it the rotations are dense and τ costs about twice
    /// the operations).
    pub robot Ur5Urdf { urdf: "../tests/data/urdf/ur5_robot.urdf", snap: 1e-9, derivatives: true }
}

dynamics! {
    /// The Franka Emika Panda from `panda.urdf` (7R): the chain to `panda_joint7`, the
    /// hand and both fingers (held at 0) merged into link 7.
    pub robot PandaUrdf { urdf: "../tests/data/urdf/panda.urdf", last_joint: panda_joint7, derivatives: true }
}

dynamics! {
    /// The Unitree Z1 from `z1.urdf` (6R; axes z, y, y, y, z, x): the chain to `joint6`,
    /// the gripper held at 0 and merged into link 6.
    pub robot Z1 { urdf: "../tests/data/urdf/z1.urdf", last_joint: joint6, derivatives: true }
}
