//! Spool orders and speeds from once-per-revolution tach pulses: the
//! orders the feature table reads (1×, 2×, ½×, ⅓×, N×), the mean speed and
//! its per-revolution variation. The lines themselves are read from the
//! order spectrum of [`super::order_tracking`].

use super::error::{FeatureError, Result};

/// Speed of a spool from its tach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpoolSpeed {
    /// Mean speed (rev/s = Hz): revolutions / (last − first pulse time).
    pub mean_hz: f64,
    /// Standard deviation of the per-revolution speeds over their mean
    /// (dimensionless; 0 at constant speed).
    pub variation: f64,
}

impl SpoolSpeed {
    /// From pulse times (s), at least 3, finite and strictly increasing;
    /// `name` names the tach in errors.
    pub fn from_pulses(name: &'static str, pulses_s: &[f64]) -> Result<Self> {
        check_pulses(name, pulses_s)?;
        let revolutions = (pulses_s.len() - 1) as f64;
        let mean_hz = revolutions / (pulses_s[pulses_s.len() - 1] - pulses_s[0]);
        let speeds = pulses_s.windows(2).map(|w| 1.0 / (w[1] - w[0]));
        let mean_of_speeds = speeds.clone().sum::<f64>() / revolutions;
        let var = speeds.map(|s| (s - mean_of_speeds).powi(2)).sum::<f64>() / revolutions;
        Ok(Self {
            mean_hz,
            variation: var.sqrt() / mean_of_speeds,
        })
    }
}

/// Requires at least 3 pulse times (s), finite and strictly increasing;
/// `name` names the tach in errors.
pub(crate) fn check_pulses(name: &'static str, pulses_s: &[f64]) -> Result<()> {
    if pulses_s.len() < 3 {
        return Err(FeatureError::TooShort {
            name,
            len: pulses_s.len(),
            min: 3,
        });
    }
    if let Some(index) = pulses_s.iter().position(|t| !t.is_finite()) {
        return Err(FeatureError::NonFinite {
            name,
            index,
            value: pulses_s[index],
        });
    }
    match pulses_s.windows(2).position(|w| w[1] <= w[0]) {
        Some(i) => Err(FeatureError::NotIncreasing {
            name,
            index: i + 1,
            value: pulses_s[i + 1],
            previous: pulses_s[i],
        }),
        None => Ok(()),
    }
}

/// An order of a spool as a fraction p/q of its speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Order {
    pub numerator: u32,
    pub denominator: u32,
}

impl Order {
    /// 1×, 2×, ½×, ⅓× and, with a blade count, N×.
    pub fn standard(blade_count: Option<usize>) -> Vec<Order> {
        let mut orders: Vec<Order> = [(1, 1), (2, 1), (1, 2), (1, 3)]
            .into_iter()
            .map(|(numerator, denominator)| Order {
                numerator,
                denominator,
            })
            .collect();
        if let Some(n) = blade_count {
            orders.push(Order {
                numerator: n as u32,
                denominator: 1,
            });
        }
        orders
    }

    pub fn value(&self) -> f64 {
        self.numerator as f64 / self.denominator as f64
    }

    /// "1x", "2x", "1_2x" (½×), "1_3x", "6x".
    pub fn label(&self) -> String {
        if self.denominator == 1 {
            format!("{}x", self.numerator)
        } else {
            format!("{}_{}x", self.numerator, self.denominator)
        }
    }
}
