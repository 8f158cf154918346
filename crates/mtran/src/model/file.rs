//! The model file: a magic number, the format version, the [`ModelKey`], a CRC-32 of the
//! body, then the body: the [`MotionModel`] in `postcard`'s compact binary form (which holds
//! the key again). Reading checks every part, so a changed byte anywhere is refused rather
//! than decoded into other numbers, and [`MotionModel::read_for`] refuses a model built for
//! another robot, input set, physics, physics engine, `dt` or build (a stale model is never
//! used silently). A file of an earlier format (2, without the checksum and the engine in its
//! key; 3, without the blocks' corners, [`super::Entry::corners`]) is refused with the command
//! that rebuilds it.

use super::{ModelKey, MotionModel};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The version of the model file format (part of every [`ModelKey`]).
pub const MODEL_FORMAT: u32 = 4;

/// Format 2: the magic number, then `postcard` of `(2, model)`; its key did not cover the
/// physics engine or the build version.
const FORMAT_2: u32 = 2;

/// Format 3: this layout, but its entries held the block centres' rectangles only.
const FORMAT_3: u32 = 3;

/// Bytes before the body: magic, format, key, checksum.
const HEADER: usize = 8 + 4 + 8 + 4;

const MAGIC: &[u8; 8] = b"MTRANMM\x01";

/// The model of the built-in nine-module robot with Table I, the default physics and
/// `dt = 2 s`, shipped with the library (rebuild it with the `model` command).
static BUILTIN: &[u8] = include_bytes!("../../data/nine_module_table1.mtm");

/// The model of the built-in nine-module robot with the evolved input set
/// (`InputSet::evolved`), the default physics and `dt = 2 s` (rebuild it with
/// `model --inputs evolved --out crates/mtran/data/nine_module_evolved.mtm`).
static BUILTIN_EVOLVED: &[u8] = include_bytes!("../../data/nine_module_evolved.mtm");

/// The model of the built-in nine-module robot with Table I followed by the evolved set
/// (`InputSet::table1_evolved`, the shipped scenarios' set), the default physics and
/// `dt = 2 s`: the Table I model extended by the evolved inputs' entries (rebuild it with
/// `model --inputs table1_evolved --extend crates/mtran/data/nine_module_table1.mtm --out
/// crates/mtran/data/nine_module_table1_evolved.mtm`).
static BUILTIN_TABLE1_EVOLVED: &[u8] = include_bytes!("../../data/nine_module_table1_evolved.mtm");

/// The models of the other built-in robots with their learned input sets
/// (`InputSet::builtin("NAME_learned")`), the default physics and `dt = 2 s`, as `learn NAME`
/// wrote them (`scenarios/robots/README.md`).
static BUILTIN_LEARNED: [(&[u8], &str); 6] = [
    (include_bytes!("../../data/caterpillar9_learned.mtm"), "<built-in caterpillar9_learned model>"),
    (include_bytes!("../../data/caterpillar5_learned.mtm"), "<built-in caterpillar5_learned model>"),
    (include_bytes!("../../data/caterpillar3_learned.mtm"), "<built-in caterpillar3_learned model>"),
    (include_bytes!("../../data/mini_walker_learned.mtm"), "<built-in mini_walker_learned model>"),
    (include_bytes!("../../data/folded5_learned.mtm"), "<built-in folded5_learned model>"),
    (include_bytes!("../../data/folded3_learned.mtm"), "<built-in folded3_learned model>"),
];

/// Why a motion model cannot be built, read or used.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// Reading or writing the file failed.
    #[error("model file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        source: std::io::Error,
    },
    /// The file is not a model file of this format.
    #[error("model file {path}: {why}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// The model was built for something else (robot, inputs, physics, `dt` or build method).
    #[error(
        "model file {path} is stale: built for key {found}, this scenario needs {expected}; rebuild it with the `model` command"
    )]
    Stale {
        /// The file.
        path: PathBuf,
        /// Its key.
        found: ModelKey,
        /// The key needed.
        expected: ModelKey,
    },
    /// No model for this key exists and building was not allowed.
    #[error(
        "no motion model for key {0} (robot, input set, physics and dt of the scenario); build it with the `model` command \
         (`model SCENARIO`, or `learn ROBOT` for a structure's learned set) or allow building (`plan --build-model`)"
    )]
    Missing(ModelKey),
    /// A physics rollout of the build failed.
    #[error("model build: {0}")]
    Sim(#[from] mtran_sim::SimError),
    /// No valid history reaches a stance of the input set.
    #[error("model build: no valid history of two inputs reaches {0}")]
    NoHistory(String),
    /// The build's thread pool cannot start.
    #[error("model build: cannot start threads: {0}")]
    Pool(String),
    /// The build was cancelled.
    #[error("model build cancelled")]
    Cancelled,
    /// The planning run's time limit ran out while its missing model was being built.
    #[error(
        "the time limit of {seconds} s ran out while building the motion model ({}; nothing was written): build it once with the `model` command, which has no time limit, or give a longer limit",
        built_so_far(*.done, *.total)
    )]
    OutOfTime {
        /// The time limit, s.
        seconds: f64,
        /// Entries built when it ran out.
        done: usize,
        /// Entries of the whole model.
        total: usize,
    },
    /// A model to extend is not a model of the first inputs of the new set.
    #[error(
        "model extension: the base model (key {base}, {inputs} inputs) is not a model of the first {inputs} inputs of this set, robot, physics and dt (key {expected})"
    )]
    NotAPrefix {
        /// The base model's key.
        base: ModelKey,
        /// Its number of inputs.
        inputs: usize,
        /// The key those first inputs would need.
        expected: ModelKey,
    },
    /// An added input has a stance the base model has no context for.
    #[error(
        "model extension: input {input} has a stance ({stance}) the base model has no context for; build the model anew"
    )]
    NewStance {
        /// The input's index in the new set.
        input: usize,
        /// Its stance's `beta1..4`.
        stance: String,
    },
}

impl MotionModel {
    /// The model in file form.
    pub fn to_bytes(&self) -> Vec<u8> {
        let body = postcard::to_allocvec(self).expect("plain data serialises");
        let mut out = MAGIC.to_vec();
        out.extend(MODEL_FORMAT.to_le_bytes());
        out.extend(self.key.0.to_le_bytes());
        out.extend(crc32fast::hash(&body).to_le_bytes());
        out.extend(body);
        out
    }

    /// The key in a model file's header, read without decoding the model (`None` for a file
    /// too short or of another format).
    pub fn key_of_bytes(bytes: &[u8]) -> Option<ModelKey> {
        let body = bytes.strip_prefix(MAGIC.as_slice())?;
        let format = u32::from_le_bytes(body.get(..4)?.try_into().ok()?);
        (format == MODEL_FORMAT).then(|| ModelKey(u64::from_le_bytes(body[4..12].try_into().expect("8 bytes"))))
    }

    /// A model from file bytes; `path` labels errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, ModelError> {
        let bad = |why: String| ModelError::Format { path: path.to_path_buf(), why };
        let rest = bytes.strip_prefix(MAGIC.as_slice()).ok_or_else(|| bad("not an mtran motion model file".into()))?;
        let word = |r: std::ops::Range<usize>| rest.get(r).map(|b| b.to_vec());
        let format = word(0..4).map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")));
        match format {
            Some(MODEL_FORMAT) => {}
            Some(v @ (FORMAT_2 | FORMAT_3)) => {
                return Err(bad(format!(
                    "format version {v}, this mtran reads {MODEL_FORMAT} (its entries do not hold the blocks' \
                     corners): rebuild it with the `model` command"
                )));
            }
            Some(v) => return Err(bad(format!("format version {v}, this mtran reads {MODEL_FORMAT}"))),
            None => return Err(bad("truncated".into())),
        }
        let (Some(key), Some(sum)) = (word(4..12), word(12..16)) else { return Err(bad("truncated".into())) };
        let key = ModelKey(u64::from_le_bytes(key.try_into().expect("8 bytes")));
        let sum = u32::from_le_bytes(sum.try_into().expect("4 bytes"));
        let body = &bytes[HEADER..];
        if crc32fast::hash(body) != sum {
            return Err(bad("damaged: its checksum does not match its content (a changed byte); rebuild it".into()));
        }
        let model: MotionModel = postcard::from_bytes(body).map_err(|e| bad(format!("corrupt: {e}")))?;
        if model.key != key {
            return Err(bad(format!("damaged: its header says key {key}, its body {}", model.key)));
        }
        if model.entries.len() != model.situations.len() * model.inputs || model.repeats.len() != model.inputs {
            return Err(bad("entry count does not match situations x inputs".into()));
        }
        Ok(model)
    }

    /// Reads a model file.
    pub fn read(path: &Path) -> Result<Self, ModelError> {
        let bytes = std::fs::read(path).map_err(|source| ModelError::Io { path: path.to_path_buf(), source })?;
        Self::from_bytes(&bytes, path)
    }

    /// Reads a model file and checks it was built for `key` ([`ModelError::Stale`] if not).
    pub fn read_for(path: &Path, key: ModelKey) -> Result<Self, ModelError> {
        let m = Self::read(path)?;
        if m.key != key {
            return Err(ModelError::Stale { path: path.to_path_buf(), found: m.key, expected: key });
        }
        Ok(m)
    }

    /// Checks that the model fits `inputs` and `dt` (as its key says it does; this catches a
    /// damaged file whose key survived): one entry per context and input, one repeat entry per
    /// input, a context for every stance of the set, the start first.
    pub fn check_fits(
        &self,
        inputs: &[mtran_core::params::CoherentParams],
        dt: f64,
        path: &Path,
    ) -> Result<(), ModelError> {
        let bad = |why: &str| Err(ModelError::Format { path: path.to_path_buf(), why: why.into() });
        if self.inputs != inputs.len() || self.dt != dt {
            return bad("built for another input set or dt than its key says");
        }
        if self.situations.first().is_none_or(|c| c.stance_key.is_some()) || self.situations_after(inputs).is_none() {
            return bad("its contexts do not match the stances of the input set");
        }
        Ok(())
    }

    /// Writes the model to `path` (through a temporary file, so a failed write never leaves a
    /// half-written model).
    pub fn write(&self, path: &Path) -> Result<(), ModelError> {
        let io = |source| ModelError::Io { path: path.to_path_buf(), source };
        if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
        std::fs::write(&tmp, self.to_bytes()).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// The model shipped with the library (the nine-module robot, Table I, default physics,
    /// `dt = 2 s`), if this build carries one.
    pub fn builtin() -> Result<Option<Self>, ModelError> {
        Self::shipped(BUILTIN, "<built-in model>")
    }

    /// The model shipped for the nine-module robot with the evolved input set (default
    /// physics, `dt = 2 s`), if this build carries one.
    pub fn builtin_evolved() -> Result<Option<Self>, ModelError> {
        Self::shipped(BUILTIN_EVOLVED, "<built-in evolved model>")
    }

    /// The model shipped for the nine-module robot with Table I followed by the evolved set
    /// (default physics, `dt = 2 s`), if this build carries one.
    pub fn builtin_table1_evolved() -> Result<Option<Self>, ModelError> {
        Self::shipped(BUILTIN_TABLE1_EVOLVED, "<built-in table1_evolved model>")
    }

    /// The shipped model whose key is `key`, if any ([`MotionModel::builtin`],
    /// [`MotionModel::builtin_evolved`], [`MotionModel::builtin_table1_evolved`], and the
    /// other built-in robots' learned models); each is decoded only until one matches.
    pub fn builtin_for(key: ModelKey) -> Result<Option<Self>, ModelError> {
        let nine = [
            (BUILTIN_EVOLVED, "<built-in evolved model>"),
            (BUILTIN_TABLE1_EVOLVED, "<built-in table1_evolved model>"),
            (BUILTIN, "<built-in model>"),
        ];
        for (bytes, label) in nine.into_iter().chain(BUILTIN_LEARNED) {
            if Self::key_of_bytes(bytes) == Some(key) {
                return Self::shipped(bytes, label);
            }
        }
        Ok(None)
    }

    /// A model compiled into the library, if its file was not empty.
    fn shipped(bytes: &[u8], label: &str) -> Result<Option<Self>, ModelError> {
        if bytes.is_empty() {
            return Ok(None);
        }
        Self::from_bytes(bytes, Path::new(label)).map(Some)
    }

    /// The file name of the model for `key` in a model folder: `<key>.mtm`.
    pub fn file_name(key: ModelKey) -> String {
        format!("{key}.mtm")
    }
}

/// How far a build had come: entries of all, or that it had not reached its entries yet.
fn built_so_far(done: usize, total: usize) -> String {
    if total == 0 { "before its entries, in the start states".into() } else { format!("{done} of {total} entries") }
}
