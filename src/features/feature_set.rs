//! An ordered list of named features: one CSV row, with the column
//! metadata (unit, meaning) the sidecar JSON needs.

use serde::Serialize;

/// One feature: stable snake-case name, unit string ("Hz", "1" for
/// dimensionless, the signal unit, …), meaning and value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Feature {
    pub name: String,
    pub unit: String,
    pub meaning: String,
    #[serde(skip)]
    pub value: f64,
}

/// Features in a fixed order. For a given [`super::Context`] and signal
/// length the names and their order do not depend on the signal values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FeatureSet {
    features: Vec<Feature>,
}

impl FeatureSet {
    pub fn new() -> Self {
        Self::default()
    }

    /// Append a feature.
    pub fn push(
        &mut self,
        name: impl Into<String>,
        unit: impl Into<String>,
        meaning: impl Into<String>,
        value: f64,
    ) {
        self.features.push(Feature {
            name: name.into(),
            unit: unit.into(),
            meaning: meaning.into(),
            value,
        });
    }

    /// Value of the feature called `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.features
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.value)
    }

    pub fn features(&self) -> &[Feature] {
        &self.features
    }

    pub fn len(&self) -> usize {
        self.features.len()
    }

    pub fn is_empty(&self) -> bool {
        self.features.is_empty()
    }
}
