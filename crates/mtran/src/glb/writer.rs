//! The glTF document of `replay.glb` as it is built: buffer views and accessors over one
//! binary buffer, materials, meshes and nodes, and the GLB container they end in.

use super::meshes::TriMesh;
use gltf_json as json;
use json::validation::{Checked, USize64};
use std::collections::BTreeMap;

/// Collects the document and its binary buffer.
#[derive(Default)]
pub(super) struct Builder {
    pub(super) root: json::Root,
    pub(super) bin: Vec<u8>,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned).
    fn view(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> json::Index<json::buffer::View> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Checked::Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    /// An accessor of `count` elements of `kind` over a fresh view of `bytes`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn accessor(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
        count: usize,
        component: json::accessor::ComponentType,
        kind: json::accessor::Type,
        min: Option<json::Value>,
        max: Option<json::Value>,
    ) -> json::Index<json::Accessor> {
        let view = self.view(bytes, target);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Checked::Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(kind),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A vec3 float accessor, with its bounds if `bounds`.
    pub(super) fn vec3(
        &mut self,
        v: &[[f32; 3]],
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> json::Index<json::Accessor> {
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        if bounds {
            for p in v {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        let (min, max) = if bounds { (Some(serde_json::json!(lo)), Some(serde_json::json!(hi))) } else { (None, None) };
        let bytes: Vec<u8> = v.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
        self.accessor(&bytes, target, v.len(), json::accessor::ComponentType::F32, json::accessor::Type::Vec3, min, max)
    }

    pub(super) fn material(&mut self, name: &str, colour: [f32; 4]) -> json::Index<json::Material> {
        self.root.push(json::Material {
            name: Some(name.to_string()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(colour),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.6),
                ..Default::default()
            },
            double_sided: true,
            ..Default::default()
        })
    }

    pub(super) fn primitive(&mut self, m: &TriMesh, material: json::Index<json::Material>) -> json::mesh::Primitive {
        use json::buffer::Target::{ArrayBuffer, ElementArrayBuffer};
        let pos = self.vec3(&m.positions, Some(ArrayBuffer), true);
        let nor = self.vec3(&m.normals, Some(ArrayBuffer), false);
        let idx_bytes: Vec<u8> = m.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let idx = self.accessor(
            &idx_bytes,
            Some(ElementArrayBuffer),
            m.indices.len(),
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            None,
            None,
        );
        let mut attributes = BTreeMap::new();
        attributes.insert(Checked::Valid(json::mesh::Semantic::Positions), pos);
        attributes.insert(Checked::Valid(json::mesh::Semantic::Normals), nor);
        json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(idx),
            material: Some(material),
            mode: Checked::Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    pub(super) fn mesh(&mut self, name: &str, primitives: Vec<json::mesh::Primitive>) -> json::Index<json::Mesh> {
        self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_string()),
            primitives,
            weights: None,
        })
    }

    pub(super) fn node(&mut self, name: &str, mesh: json::Index<json::Mesh>, t: [f32; 3], r: [f32; 4]) {
        self.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name.to_string()),
            translation: Some(t),
            rotation: Some(json::scene::UnitQuaternion(r)),
            ..Default::default()
        });
    }

    /// The scene of every node, the buffer, and the GLB container.
    pub(super) fn finish(mut self) -> std::io::Result<Vec<u8>> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let nodes = (0..self.root.nodes.len() as u32).map(json::Index::new).collect();
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some("mtran".into()),
            nodes,
        });
        self.root.scene = Some(scene);
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        self.root.asset = json::Asset {
            generator: Some(format!("mtran {}", env!("CARGO_PKG_VERSION"))),
            version: "2.0".into(),
            ..Default::default()
        };
        let text = json::serialize::to_vec(&self.root).map_err(std::io::Error::other)?;
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header { magic: *b"glTF", version: 2, length: 0 },
            json: std::borrow::Cow::Owned(text),
            bin: Some(std::borrow::Cow::Owned(self.bin)),
        };
        glb.to_vec().map_err(std::io::Error::other)
    }
}
