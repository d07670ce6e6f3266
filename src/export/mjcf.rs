//! A robot as a MuJoCo model (MJCF): the rigid segments of its assembly as bodies of boxes
//! with their blocks' masses, its hinges as hinge joints with their stops, its servos as
//! position actuators with the servo's gain, damping and torque limit, and the ground's
//! friction, so a user who simulates in MuJoCo runs the very robot the app runs.
//!
//! MuJoCo's world is z-up and the app's y-up: a point (x, y, z) of the app is (x, -z, y)
//! here, a rotation that keeps every hinge's sense. MuJoCo bodies form a tree; a hinge that
//! closes a loop of segments becomes two point constraints on its axis (`<connect>`), which
//! leave the turn about the axis free but hold neither its stops nor a servo.

use crate::sim::assembly::{Assembly, Joint, Linkage, SegmentPlan};
use crate::sim::physics::{
    DROP_HEIGHT_M, FREE_HINGE_DAMPING_NMS_PER_RAD, FRICTION, GRAVITY_M_S2, HINGE_LIMIT_RAD,
    MOTOR_DAMPING_NMS_PER_RAD, MOTOR_STIFFNESS_NM_PER_RAD, segment_mass,
};
use bevy::math::Vec3;
use std::fmt::Write;

/// MuJoCo's timestep in the file: a quarter of the app's 1/60 s, the largest at which
/// MuJoCo's servos on these robots stay stable. Its default soft stops still let hinges
/// 0.2 to 1.0 rad past there; 1/960 s with stiff stops holds them within 0.05 rad
/// (docs/performance.md, "Against MuJoCo"), and `scripts/mujoco_compare.py` chooses both
/// per robot.
const MJCF_TIMESTEP_S: f64 = 1.0 / 240.0;

/// The MJCF text of the robot `assembly`, named `name`, dropped as the app drops it: its
/// footprint centred on the origin and its lowest point [`DROP_HEIGHT_M`] above the ground.
pub fn mjcf(name: &str, assembly: &Assembly) -> String {
    let tree = Tree::of(assembly);
    let mut xml = String::new();
    let _ = writeln!(xml, "<mujoco model=\"{}\">", escape(name));
    let _ = writeln!(xml, "  <compiler angle=\"radian\" autolimits=\"true\"/>");
    let _ = writeln!(
        xml,
        "  <option timestep=\"{}\" gravity=\"0 0 {}\" integrator=\"implicitfast\"/>",
        num(MJCF_TIMESTEP_S as f32),
        num(-GRAVITY_M_S2)
    );
    let _ = writeln!(
        xml,
        "  <default><geom friction=\"{} 0.005 0.0001\" rgba=\"0.8 0.6 0.3 1\"/></default>",
        num(FRICTION)
    );
    xml.push_str("  <worldbody>\n");
    xml.push_str("    <light pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n");
    xml.push_str(
        "    <geom name=\"ground\" type=\"plane\" size=\"100 100 0.1\" rgba=\"0.35 0.4 0.35 1\"/>\n",
    );
    let (lowest, footprint) = (assembly.lowest_point(), assembly.footprint_centre());
    let root = Vec3::new(-footprint.x, DROP_HEIGHT_M - lowest, -footprint.z);
    tree.write_body(&mut xml, assembly, 0, root, 2);
    xml.push_str("  </worldbody>\n");
    write_loops(&mut xml, assembly, &tree);
    write_actuators(&mut xml, assembly, &tree);
    xml.push_str("</mujoco>\n");
    xml
}

/// The segments as a tree from the core: each segment's joint to its parent, and its children.
struct Tree {
    /// For each segment but the core, the joint (index into the assembly's) that links it.
    parent_joint: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    /// Joints that close a loop.
    loops: Vec<usize>,
}

impl Tree {
    fn of(assembly: &Assembly) -> Tree {
        let n = assembly.segments.len();
        let mut tree = Tree {
            parent_joint: vec![None; n],
            children: vec![Vec::new(); n],
            loops: Vec::new(),
        };
        for (k, (linkage, j)) in assembly.linkages().into_iter().zip(&assembly.joints).enumerate() {
            match linkage {
                Linkage::Link { child_is_base } => {
                    let (parent, child) = if child_is_base {
                        (j.moving, j.base)
                    } else {
                        (j.base, j.moving)
                    };
                    tree.parent_joint[child] = Some(k);
                    tree.children[parent].push(child);
                }
                Linkage::ClosesLoop => tree.loops.push(k),
            }
        }
        tree
    }

    /// Segment `s` and its subtree, its frame at `pos` in its parent's (MuJoCo axes after
    /// conversion), indented by `depth` levels.
    fn write_body(&self, xml: &mut String, assembly: &Assembly, s: usize, pos: Vec3, depth: usize) {
        let pad = "  ".repeat(depth);
        let segment = &assembly.segments[s];
        let _ = writeln!(xml, "{pad}<body name=\"{}\" pos=\"{}\">", body_name(s), vec(pos));
        if s == 0 {
            let _ = writeln!(xml, "{pad}  <freejoint name=\"root\"/>");
        }
        write_inertial(xml, segment, &pad);
        if let Some(k) = self.parent_joint[s] {
            write_hinge(xml, &assembly.joints[k], segment, s, &pad);
        }
        for b in segment.collision_boxes() {
            let _ = writeln!(
                xml,
                "{pad}  <geom type=\"box\" size=\"{}\" pos=\"{}\"/>",
                sizes(b.half_extents),
                vec(b.centre - segment.origin())
            );
        }
        for &child in &self.children[s] {
            let offset = assembly.segments[child].origin() - segment.origin();
            self.write_body(xml, assembly, child, offset, depth + 1);
        }
        let _ = writeln!(xml, "{pad}</body>");
    }
}

/// The segment's exact mass, centre of mass and inertia, from its blocks (as the app's body).
fn write_inertial(xml: &mut String, segment: &SegmentPlan, pad: &str) {
    let m = segment_mass(segment);
    let i = m.reconstruct_inertia_matrix();
    // The inertia tensor in MuJoCo's axes: R I R^T with R = (x, y, z) -> (x, -z, y).
    let (xx, yy, zz) = (i.x_axis.x, i.z_axis.z, i.y_axis.y);
    let (xy, xz, yz) = (-i.z_axis.x, i.y_axis.x, -i.z_axis.y);
    let inertia = [xx, yy, zz, xy, xz, yz].map(num).join(" ");
    let _ = writeln!(
        xml,
        "{pad}  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{inertia}\"/>",
        vec(m.local_com),
        num(m.mass()),
    );
}

/// The hinge joining segment `s` to its parent: at the hinge block's centre, its axis turned
/// so that MuJoCo's angle is the app's hinge angle (moving against base).
fn write_hinge(xml: &mut String, j: &Joint, segment: &SegmentPlan, s: usize, pad: &str) {
    let axis = if s == j.moving { j.axis } else { -j.axis };
    let damping = if j.actuated() {
        0.0
    } else {
        FREE_HINGE_DAMPING_NMS_PER_RAD
    };
    let limit = num(HINGE_LIMIT_RAD);
    let _ = writeln!(
        xml,
        "{pad}  <joint name=\"{}\" type=\"hinge\" pos=\"{}\" axis=\"{}\" range=\"-{limit} {limit}\" damping=\"{}\"/>",
        hinge_name(j.hinge),
        vec(j.anchor - segment.origin()),
        vec(axis),
        num(damping)
    );
}

/// Each loop-closing hinge as two points of its axis held together, and no contacts between
/// the segments it joins (the app's joints turn their contacts off).
fn write_loops(xml: &mut String, assembly: &Assembly, tree: &Tree) {
    if tree.loops.is_empty() {
        return;
    }
    let mut equality = String::from("  <equality>\n");
    let mut contact = String::from("  <contact>\n");
    for &k in &tree.loops {
        let j = &assembly.joints[k];
        let base = &assembly.segments[j.base];
        let half = j.axis * crate::model::BLOCK_EDGE_M as f32 / 2.0;
        for (end, side) in [(j.anchor - half, "a"), (j.anchor + half, "b")] {
            let _ = writeln!(
                equality,
                "    <connect name=\"{}_{side}\" body1=\"{}\" body2=\"{}\" anchor=\"{}\"/>",
                hinge_name(j.hinge),
                body_name(j.base),
                body_name(j.moving),
                vec(end - base.origin())
            );
        }
        let _ = writeln!(
            contact,
            "    <exclude body1=\"{}\" body2=\"{}\"/>",
            body_name(j.base),
            body_name(j.moving)
        );
    }
    xml.push_str(&equality);
    xml.push_str("  </equality>\n");
    xml.push_str(&contact);
    xml.push_str("  </contact>\n");
}

/// A position servo on every actuated hinge of the tree: MuJoCo's `position` actuator is the
/// app's servo, `kp x error - kv x speed` clamped to the hinge's torque.
fn write_actuators(xml: &mut String, assembly: &Assembly, tree: &Tree) {
    let servos: Vec<&Joint> = assembly
        .joints
        .iter()
        .enumerate()
        .filter(|(k, j)| j.actuated() && !tree.loops.contains(k))
        .map(|(_, j)| j)
        .collect();
    if servos.is_empty() {
        return;
    }
    let limit = num(HINGE_LIMIT_RAD);
    xml.push_str("  <actuator>\n");
    for j in servos {
        let torque = num(j.max_torque_nm());
        let _ = writeln!(
            xml,
            "    <position name=\"{0}\" joint=\"{0}\" kp=\"{1}\" kv=\"{2}\" ctrlrange=\"-{limit} {limit}\" forcerange=\"-{torque} {torque}\"/>",
            hinge_name(j.hinge),
            num(MOTOR_STIFFNESS_NM_PER_RAD),
            num(MOTOR_DAMPING_NMS_PER_RAD),
        );
    }
    xml.push_str("  </actuator>\n");
}

/// Segment `s`'s body name.
pub fn body_name(s: usize) -> String {
    format!("segment_{s}")
}

/// The joint and actuator name of hinge `hinge` (its birth number, as the blueprint's).
pub fn hinge_name(hinge: usize) -> String {
    format!("hinge_{hinge}")
}

/// A point or direction of the app in MuJoCo's axes.
fn to_mujoco(v: Vec3) -> Vec3 {
    Vec3::new(v.x, -v.z, v.y)
}

/// Half-extents as MJCF numbers in MuJoCo's axes (sizes are positive).
fn sizes(h: Vec3) -> String {
    format!("{} {} {}", num(h.x), num(h.z), num(h.y))
}

/// A vector of the app as MJCF numbers in MuJoCo's axes.
fn vec(v: Vec3) -> String {
    let v = to_mujoco(v);
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// A number as short as it reads back as the same `f32`, and never "-0".
fn num(x: f32) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x}")
}

/// Text safe inside an XML attribute.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
