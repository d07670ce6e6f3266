//! The robot as meshes: binary glTF with one node per block, in the palette's colours, each
//! hinge carrying a dark rod along its axis (and the axis in the node's extras); and a
//! binary STL of the whole assembly's outer surface, in millimetres.

use super::palette::{AXIS_ROD, AXIS_SRGB, HINGE_SRGB, MOTOR_SRGB, NOOP_SRGB, ROUGHNESS};
use crate::model::{BLOCK_EDGE_M, BlockKind, BodyPlan, FACES, Voxel, axis_of};
use bevy::color::{ColorToComponents, LinearRgba, Srgba};
use gltf::json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use std::borrow::Cow;
use std::collections::BTreeMap;

#[derive(Debug, thiserror::Error)]
#[error("the glTF document could not be written: {0}")]
pub struct MeshError(String);

/// Positions, normals and triangle indices of an axis-aligned box of `half` extents.
fn cuboid(half: [f32; 3]) -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u16>) {
    let (mut positions, mut normals, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    for f in FACES {
        let base = positions.len() as u16;
        positions.extend(face_corners(f, half));
        normals.extend([f.map(|c| c as f32); 4]);
        indices.extend([0, 1, 2, 0, 2, 3].map(|k| base + k));
    }
    (positions, normals, indices)
}

/// The corners of face `f` of a box of `half` extents round the origin, counter-clockwise
/// seen from outside.
fn face_corners(f: [i32; 3], half: [f32; 3]) -> [[f32; 3]; 4] {
    let n = f.map(|c| c as f32);
    let (u, v) = tangents(f);
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .map(|(su, sv)| std::array::from_fn(|i| (n[i] + su * u[i] + sv * v[i]) * half[i]))
}

/// Two unit vectors across face `f`, ordered so that u x v points out of the face.
fn tangents(f: [i32; 3]) -> ([f32; 3], [f32; 3]) {
    let a = axis_of(Voxel::from(f)).unwrap_or(0);
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let (mut u, mut v) = ([0.0; 3], [0.0; 3]);
    u[b] = 1.0;
    v[c] = f[a] as f32;
    (u, v)
}

/// The binary buffer and the JSON document being built.
#[derive(Default)]
struct Doc {
    root: json::Root,
    bin: Vec<u8>,
}

impl Doc {
    fn view(&mut self, bytes: &[u8], target: json::buffer::Target) -> json::Index<json::buffer::View> {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: Some(Valid(target)),
        })
    }

    fn accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        count: usize,
        (component, kind): (json::accessor::ComponentType, json::accessor::Type),
        bounds: Option<([f32; 3], [f32; 3])>,
    ) -> json::Index<json::Accessor> {
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: Some(USize64(0)),
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(kind),
            min: bounds.map(|(lo, _)| json::Value::from(lo.to_vec())),
            max: bounds.map(|(_, hi)| json::Value::from(hi.to_vec())),
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A primitive drawing a box of `half` extents in `material`.
    fn cuboid(&mut self, half: [f32; 3], material: json::Index<json::Material>) -> json::mesh::Primitive {
        use json::accessor::{ComponentType, Type};
        let (positions, normals, indices) = cuboid(half);
        let floats = |v: &[[f32; 3]]| {
            v.iter()
                .flatten()
                .flat_map(|f| f.to_le_bytes())
                .collect::<Vec<u8>>()
        };
        let p = self.view(&floats(&positions), json::buffer::Target::ArrayBuffer);
        let n = self.view(&floats(&normals), json::buffer::Target::ArrayBuffer);
        let index_bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let i = self.view(&index_bytes, json::buffer::Target::ElementArrayBuffer);
        let lo = half.map(|h| -h);
        let positions = self.accessor(p, 24, (ComponentType::F32, Type::Vec3), Some((lo, half)));
        let normals = self.accessor(n, 24, (ComponentType::F32, Type::Vec3), None);
        let indices = self.accessor(i, 36, (ComponentType::U16, Type::Scalar), None);
        json::mesh::Primitive {
            attributes: BTreeMap::from([
                (Valid(json::mesh::Semantic::Positions), positions),
                (Valid(json::mesh::Semantic::Normals), normals),
            ]),
            extensions: None,
            extras: Default::default(),
            indices: Some(indices),
            material: Some(material),
            mode: Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    fn material(&mut self, name: &str, [r, g, b]: [f32; 3]) -> json::Index<json::Material> {
        self.root.push(json::Material {
            name: Some(name.into()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(
                    LinearRgba::from(Srgba::rgb(r, g, b)).to_f32_array(),
                ),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(ROUGHNESS),
                ..Default::default()
            },
            ..Default::default()
        })
    }

    fn mesh(&mut self, name: &str, primitives: Vec<json::mesh::Primitive>) -> json::Index<json::Mesh> {
        self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.into()),
            primitives,
            weights: None,
        })
    }
}

/// The meshes a block can have: by kind, and for a hinge by its axis.
struct Meshes {
    noop: json::Index<json::Mesh>,
    motor: json::Index<json::Mesh>,
    /// A hinge without an axis, then one along x, y and z.
    hinge: [json::Index<json::Mesh>; 4],
}

fn meshes(doc: &mut Doc) -> Meshes {
    let half = BLOCK_EDGE_M as f32 / 2.0;
    let cube = [half; 3];
    let [noop, hinge, motor, axis] = [
        ("noop", NOOP_SRGB),
        ("hinge", HINGE_SRGB),
        ("motor", MOTOR_SRGB),
        ("axis", AXIS_SRGB),
    ]
    .map(|(name, colour)| doc.material(name, colour));
    let noop_cube = doc.cuboid(cube, noop);
    let motor_cube = doc.cuboid(cube, motor);
    let hinge_cube = doc.cuboid(cube, hinge);
    let rod = |a: usize| std::array::from_fn(|i| half * if i == a { AXIS_ROD.1 } else { AXIS_ROD.0 });
    let rods: Vec<json::mesh::Primitive> = (0..3).map(|a| doc.cuboid(rod(a), axis)).collect();
    Meshes {
        noop: doc.mesh("noop", vec![noop_cube]),
        motor: doc.mesh("motor", vec![motor_cube]),
        hinge: [
            doc.mesh("hinge", vec![hinge_cube.clone()]),
            doc.mesh("hinge x", vec![hinge_cube.clone(), rods[0].clone()]),
            doc.mesh("hinge y", vec![hinge_cube.clone(), rods[1].clone()]),
            doc.mesh("hinge z", vec![hinge_cube, rods[2].clone()]),
        ],
    }
}

/// The robot as a binary glTF file: one node per block, named `block <i> <kind>`, at its
/// grid place in metres (block 0 at the origin, y up as in the window).
pub fn glb(plan: &BodyPlan) -> Result<Vec<u8>, MeshError> {
    let mut doc = Doc::default();
    let meshes = meshes(&mut doc);
    let core = plan.blocks.first().map_or(Voxel::zeros(), |b| b.pos);
    let hinge_number = plan.hinge_numbers();
    let mut nodes = Vec::new();
    for (i, b) in plan.blocks.iter().enumerate() {
        let p = (b.pos - core).map(|c| c as f32 * BLOCK_EDGE_M as f32);
        let (mesh, extras) = match b.kind {
            BlockKind::Noop => (meshes.noop, None),
            BlockKind::Motor => (meshes.motor, None),
            BlockKind::Hinge => {
                let a = b.axis.and_then(axis_of);
                let axis = b.axis.map(|a| [a.x, a.y, a.z]);
                let extras = serde_json::json!({ "hinge": hinge_number[&i], "axis": axis });
                (meshes.hinge[a.map_or(0, |a| a + 1)], Some(extras))
            }
        };
        let extras = extras
            .map(|e| serde_json::value::to_raw_value(&e).map_err(|e| MeshError(e.to_string())))
            .transpose()?;
        nodes.push(doc.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(format!("block {i} {}", super::blueprint::kind_name(b.kind))),
            translation: Some([p.x, p.y, p.z]),
            extras,
            ..Default::default()
        }));
    }
    let scene = doc.root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some("robot".into()),
        nodes,
    });
    doc.root.scene = Some(scene);
    doc.root.buffers.push(json::Buffer {
        byte_length: USize64::from(doc.bin.len()),
        extensions: None,
        extras: Default::default(),
        name: None,
        uri: None,
    });
    let text = json::serialize::to_string(&doc.root).map_err(|e| MeshError(e.to_string()))?;
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            // Recomputed by `to_vec`.
            length: 0,
        },
        json: Cow::Owned(text.into_bytes()),
        bin: Some(Cow::Owned(doc.bin)),
    };
    glb.to_vec().map_err(|e| MeshError(e.to_string()))
}

/// The faces of blocks that touch no other block, two triangles each, outward normals, in
/// millimetres: `2 x (6 x blocks - 2 x latches)` triangles.
pub fn stl_triangles(plan: &BodyPlan) -> Vec<stl_io::Triangle> {
    let index = plan.index();
    let core = plan.blocks.first().map_or(Voxel::zeros(), |b| b.pos);
    let edge = (BLOCK_EDGE_M * 1000.0) as f32;
    let mut triangles = Vec::new();
    for b in &plan.blocks {
        let centre = (b.pos - core).map(|c| c as f32 * edge);
        for f in FACES
            .iter()
            .filter(|f| !index.contains_key(&(b.pos + Voxel::from(**f))))
        {
            let [c0, c1, c2, c3] = face_corners(*f, [edge / 2.0; 3])
                .map(|c| stl_io::Vertex::new(std::array::from_fn(|i| centre[i] + c[i])));
            let normal = stl_io::Normal::new(f.map(|c| c as f32));
            triangles.push(stl_io::Triangle {
                normal,
                vertices: [c0, c1, c2],
            });
            triangles.push(stl_io::Triangle {
                normal,
                vertices: [c0, c2, c3],
            });
        }
    }
    triangles
}

pub fn stl(plan: &BodyPlan) -> Vec<u8> {
    let triangles = stl_triangles(plan);
    let mut bytes = Vec::new();
    // Writing into memory cannot fail.
    let _ = stl_io::write_stl(&mut bytes, triangles.iter());
    bytes
}
