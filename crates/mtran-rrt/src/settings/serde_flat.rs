//! Reading [`PlannerSettings`] from a file: flat (`(kind: Rrt, seed: 1, candidates: 6)`, as
//! every scenario has always been written) or in sections (`(termination: (seed: 1), rrt:
//! (candidates: 6))`, as `plan.json` shows them), or both at once. Each field is looked up in
//! the declared table and read in its type; a field that is not there, or sits in the wrong
//! section, is an error naming it (serde's `flatten` would lose `deny_unknown_fields`, and
//! with it the error's `file:line:column`). Missing fields keep their defaults.

use super::table::{PARAMS, Section, Type, Value, param};
use super::{PlannerKind, PlannerSettings};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, de::DeserializeSeed};
use std::fmt;

/// The three sections' names.
const SECTIONS: [&str; 3] = ["termination", "rrt", "model"];

/// Every name a `planner` section may hold: the three sections and the declared parameters.
const FIELDS: [&str; SECTIONS.len() + PARAMS.len()] = {
    let mut all = [""; SECTIONS.len() + PARAMS.len()];
    let mut i = 0;
    while i < all.len() {
        all[i] = if i < SECTIONS.len() { SECTIONS[i] } else { PARAMS[i - SECTIONS.len()].name };
        i += 1;
    }
    all
};

/// Reads fields into `settings`: at the top when `section` is `None` (any parameter, or a
/// section), else only the parameters of that section.
struct Fields<'s> {
    settings: &'s mut PlannerSettings,
    section: Option<Section>,
}

impl<'de> Visitor<'de> for Fields<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("planner settings: a struct of named fields")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            let nested = match key.as_str() {
                "termination" => Some(Section::Termination),
                "rrt" => Some(Section::Rrt),
                "model" => Some(Section::Model),
                _ => None,
            };
            if let Some(section) = nested.filter(|_| self.section.is_none()) {
                map.next_value_seed(Seed { settings: self.settings, section: Some(section) })?;
                continue;
            }
            let Some(p) = param(&key).filter(|p| self.section.is_none_or(|s| s == p.section)) else {
                return Err(de::Error::unknown_field(&key, &FIELDS));
            };
            let v = match p.ty {
                Type::Int => Value::Int(map.next_value::<u64>()?),
                Type::Float => Value::Float(map.next_value::<f64>()?),
                Type::Bool => Value::Bool(map.next_value::<bool>()?),
                Type::Kind => Value::Kind(map.next_value::<PlannerKind>()?),
            };
            (p.set)(self.settings, v);
        }
        Ok(())
    }
}

/// A section's fields, read into the settings being built.
struct Seed<'s> {
    settings: &'s mut PlannerSettings,
    section: Option<Section>,
}

impl<'de> DeserializeSeed<'de> for Seed<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_struct("PlannerSettings", &FIELDS, Fields { settings: self.settings, section: self.section })
    }
}

impl<'de> Deserialize<'de> for PlannerSettings {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut settings = PlannerSettings::default();
        Seed { settings: &mut settings, section: None }.deserialize(d)?;
        Ok(settings)
    }
}
