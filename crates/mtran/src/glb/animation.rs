//! The animation `motion` of `replay.glb`: a translation and a rotation channel per body.

use super::writer::Builder;
use super::{yup_q, yup_t};
use gltf_json as json;
use json::validation::Checked;
use mtran_sim::BodyFrame;

impl Builder {
    /// The animation `motion`: per body (nodes `0..bodies`) a translation and a rotation channel.
    pub(super) fn animation(&mut self, bodies: usize, frames: &[BodyFrame]) {
        let t0 = frames[0].time;
        let times: Vec<f32> = frames.iter().map(|f| (f.time - t0) as f32).collect();
        let t_bytes: Vec<u8> = times.iter().flat_map(|t| t.to_le_bytes()).collect();
        let input = self.accessor(
            &t_bytes,
            None,
            times.len(),
            json::accessor::ComponentType::F32,
            json::accessor::Type::Scalar,
            Some(serde_json::json!([times[0]])),
            Some(serde_json::json!([times[times.len() - 1]])),
        );
        let mut channels = Vec::new();
        let mut samplers = Vec::new();
        for bi in 0..bodies {
            let ts: Vec<[f32; 3]> = frames.iter().map(|f| yup_t(&f.poses[bi])).collect();
            let rs: Vec<u8> = frames.iter().flat_map(|f| yup_q(&f.poses[bi])).flat_map(|x| x.to_le_bytes()).collect();
            let t_acc = self.vec3(&ts, None, false);
            let r_acc = self.accessor(
                &rs,
                None,
                frames.len(),
                json::accessor::ComponentType::F32,
                json::accessor::Type::Vec4,
                None,
                None,
            );
            for (acc, path) in
                [(t_acc, json::animation::Property::Translation), (r_acc, json::animation::Property::Rotation)]
            {
                let sampler = json::Index::new(samplers.len() as u32);
                samplers.push(json::animation::Sampler {
                    extensions: None,
                    extras: Default::default(),
                    input,
                    interpolation: Checked::Valid(json::animation::Interpolation::Linear),
                    output: acc,
                });
                channels.push(json::animation::Channel {
                    sampler,
                    target: json::animation::Target {
                        extensions: None,
                        extras: Default::default(),
                        node: json::Index::new(bi as u32),
                        path: Checked::Valid(path),
                    },
                    extensions: None,
                    extras: Default::default(),
                });
            }
        }
        self.root.push(json::Animation {
            extensions: None,
            extras: Default::default(),
            channels,
            name: Some("motion".into()),
            samplers,
        });
    }
}
