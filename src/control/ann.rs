//! Feed-forward networks in MATLAB's conventions, evaluated from a JSON file.
//!
//! The seed's navigation law (Eq. 40) and acceleration law (Eq. 42) are
//! feed-forward networks whose first and second layers use a hyperbolic-tangent
//! sigmoid and whose last layer is linear (MATLAB `tansig`, `tansig`,
//! `purelin`). As MATLAB's `feedforwardnet` does, inputs are first mapped to
//! [−1, 1] row by row with `mapminmax`, and outputs mapped back:
//!
//! ```text
//! x̂ = 2 (x − x_min) / (x_max − x_min) − 1
//! a₀ = x̂,  a_l = f_l(W_l a_(l−1) + b_l)
//! y = (a_L + 1) (y_max − y_min) / 2 + y_min
//! ```
//!
//! ## Weights file
//!
//! ```json
//! {
//!   "format": "biofish-mlp-1",
//!   "description": "navigation law, Eq. 40",
//!   "inputs": ["theta_root", "k_root", "dy_bar"],
//!   "outputs": ["theta_root_next"],
//!   "input_min": [-1.05, -2.0, -1.0],  "input_max": [1.05, 2.0, 1.0],
//!   "output_min": [-1.05],             "output_max": [1.05],
//!   "layers": [
//!     { "activation": "tanh",   "weights": [[...3 values...], ...], "biases": [...] },
//!     { "activation": "tanh",   "weights": [...], "biases": [...] },
//!     { "activation": "linear", "weights": [[...]], "biases": [...] }
//!   ]
//! }
//! ```
//!
//! `weights` is row-major, one row per neuron of the layer and one column per
//! neuron of the layer before (MATLAB's `IW{1,1}`, `LW{2,1}`, `LW{3,2}`).
//! `description`, `inputs` and `outputs` (names) are optional and only documentation.
//! `activation` is `tanh` (alias `tansig`) or `linear` (alias `purelin`); any
//! number of layers is accepted. Unknown fields are an error.
//!
//! ## Reference
//! M. H. Beale, M. T. Hagan, H. B. Demuth, *Deep Learning Toolbox User's Guide*,
//! MathWorks: `mapminmax`, `tansig`, `purelin`, `feedforwardnet`.
//! Galls & Rediniotis 2007, Eqs. 40 and 42.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::ControlError;
use crate::check::{self, InvalidParameter};

/// The tag in the `format` field of a weights file.
pub const MLP_FORMAT: &str = "biofish-mlp-1";

/// A layer's transfer function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// Hyperbolic tangent (MATLAB's `tansig`).
    #[serde(alias = "tansig")]
    Tanh,
    /// Identity (MATLAB's `purelin`).
    #[serde(alias = "purelin")]
    Linear,
}

/// One fully connected layer: `f(W a + b)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// The transfer function f.
    pub activation: Activation,
    /// Weight matrix W, one row per neuron, one column per input of the layer.
    pub weights: Vec<Vec<f64>>,
    /// Bias b, one per neuron.
    pub biases: Vec<f64>,
}

/// A validated network with its input and output scaling.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mlp {
    /// The file format tag, [`MLP_FORMAT`].
    pub format: String,
    /// Free text: where the weights come from.
    #[serde(default)]
    pub description: String,
    /// Names of the inputs, in order (documentation only).
    #[serde(default)]
    pub inputs: Vec<String>,
    /// Names of the outputs, in order (documentation only).
    #[serde(default)]
    pub outputs: Vec<String>,
    /// Lower end of each input's range, mapped to −1.
    pub input_min: Vec<f64>,
    /// Upper end of each input's range, mapped to +1.
    pub input_max: Vec<f64>,
    /// Lower end of each output's range, mapped from −1.
    pub output_min: Vec<f64>,
    /// Upper end of each output's range, mapped from +1.
    pub output_max: Vec<f64>,
    /// The layers, input side first.
    pub layers: Vec<Layer>,
}

impl Mlp {
    /// Parses and validates a weights file's text.
    pub fn from_json(text: &str) -> Result<Self, ControlError> {
        let mlp: Mlp =
            serde_json::from_str(text).map_err(|e| ControlError::Weights(e.to_string()))?;
        mlp.validate()?;
        Ok(mlp)
    }

    /// Reads, parses and validates a weights file.
    pub fn load(path: &Path) -> Result<Self, ControlError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ControlError::Weights(format!("{}: {e}", path.display())))?;
        Self::from_json(&text)
            .map_err(|e| ControlError::Weights(format!("{}: {e}", path.display())))
    }

    /// Number of inputs.
    pub fn n_inputs(&self) -> usize {
        self.input_min.len()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.output_min.len()
    }

    /// Checks the format tag, that the layer sizes chain, and that every
    /// number is finite with max > min for every scaled row.
    pub fn validate(&self) -> Result<(), ControlError> {
        if self.format != MLP_FORMAT {
            return Err(
                InvalidParameter::new("format", &self.format, "must be \"biofish-mlp-1\"").into(),
            );
        }
        check_range("input", &self.input_min, &self.input_max)?;
        check_range("output", &self.output_min, &self.output_max)?;
        if self.layers.is_empty() {
            return Err(InvalidParameter::new("layers", "[]", "at least one layer").into());
        }
        let mut width = self.n_inputs();
        for (l, layer) in self.layers.iter().enumerate() {
            let name = |what: &str| format!("layers[{}].{what}", l + 1);
            if layer.weights.is_empty() || layer.weights.len() != layer.biases.len() {
                return Err(InvalidParameter::new(
                    name("biases"),
                    format!("{} values", layer.biases.len()),
                    &format!("must match the {} weight rows (> 0)", layer.weights.len()),
                )
                .into());
            }
            for (r, row) in layer.weights.iter().enumerate() {
                if row.len() != width {
                    return Err(InvalidParameter::new(
                        format!("layers[{}].weights[{}]", l + 1, r + 1),
                        format!("{} values", row.len()),
                        &format!("must have {width}, the width of the layer before"),
                    )
                    .into());
                }
            }
            let all = layer.weights.iter().flatten().chain(&layer.biases);
            check::all_finite(name("weights"), all)?;
            width = layer.weights.len();
        }
        if width != self.n_outputs() {
            return Err(InvalidParameter::new(
                "output_min",
                format!("{} values", self.n_outputs()),
                &format!("must match the last layer's {width} neurons"),
            )
            .into());
        }
        Ok(())
    }

    /// Evaluates the network on one input vector (see the module docs).
    pub fn eval(&self, x: &[f64]) -> Result<Vec<f64>, ControlError> {
        if x.len() != self.n_inputs() {
            return Err(InvalidParameter::new(
                "inputs",
                format!("{} values", x.len()),
                &format!("the network takes {}", self.n_inputs()),
            )
            .into());
        }
        check::all_finite("inputs", x)?;
        let mut a: Vec<f64> = x
            .iter()
            .zip(self.input_min.iter().zip(&self.input_max))
            .map(|(x, (lo, hi))| 2.0 * (x - lo) / (hi - lo) - 1.0)
            .collect();
        for layer in &self.layers {
            a = layer
                .weights
                .iter()
                .zip(&layer.biases)
                .map(|(row, b)| {
                    let z = row.iter().zip(&a).map(|(w, a)| w * a).sum::<f64>() + b;
                    match layer.activation {
                        Activation::Tanh => z.tanh(),
                        Activation::Linear => z,
                    }
                })
                .collect();
        }
        Ok(a.iter()
            .zip(self.output_min.iter().zip(&self.output_max))
            .map(|(y, (lo, hi))| (y + 1.0) * (hi - lo) / 2.0 + lo)
            .collect())
    }
}

fn check_range(which: &str, min: &[f64], max: &[f64]) -> Result<(), ControlError> {
    if min.is_empty() || min.len() != max.len() {
        return Err(InvalidParameter::new(
            format!("{which}_max"),
            format!("{} values", max.len()),
            &format!("must match {which}_min's {} values (> 0)", min.len()),
        )
        .into());
    }
    for (i, (lo, hi)) in min.iter().zip(max).enumerate() {
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            return Err(InvalidParameter::new(
                format!("{which}_max[{}]", i + 1),
                hi,
                &format!("must be finite and > {which}_min[{}] = {lo}", i + 1),
            )
            .into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One input, one tanh neuron, a linear output: y = 3 tanh(0.5 x̂ + 0.1) with
    /// x̂ = 2 (x − 0)/(4 − 0) − 1, then mapped back from [−1, 1] to [−2, 2].
    fn tiny() -> &'static str {
        r#"{"format": "biofish-mlp-1",
            "input_min": [0.0], "input_max": [4.0],
            "output_min": [-2.0], "output_max": [2.0],
            "layers": [
              {"activation": "tansig", "weights": [[0.5]], "biases": [0.1]},
              {"activation": "purelin", "weights": [[3.0]], "biases": [0.0]}
            ]}"#
    }

    #[test]
    fn evaluates_the_matlab_formula() {
        let net = Mlp::from_json(tiny()).unwrap();
        let x = 3.0;
        let xh = 2.0 * x / 4.0 - 1.0;
        let a = 3.0 * (0.5 * xh + 0.1_f64).tanh();
        let expected = (a + 1.0) * 4.0 / 2.0 - 2.0;
        let y = net.eval(&[x]).unwrap();
        assert!((y[0] - expected).abs() < 1e-15, "{y:?} vs {expected}");
    }

    #[test]
    fn unknown_fields_and_bad_shapes_are_errors() {
        let e =
            Mlp::from_json(&tiny().replace("\"biases\": [0.1]", "\"bias\": [0.1]")).unwrap_err();
        assert!(e.to_string().contains("bias"), "{e}");
        let e = Mlp::from_json(&tiny().replace("[[3.0]]", "[[3.0, 1.0]]")).unwrap_err();
        assert!(e.to_string().contains("layers[2].weights[1]"), "{e}");
        let e = Mlp::from_json(&tiny().replace("\"input_max\": [4.0]", "\"input_max\": [0.0]"))
            .unwrap_err();
        assert!(e.to_string().contains("input_max[1]"), "{e}");
        let net = Mlp::from_json(tiny()).unwrap();
        assert!(net.eval(&[1.0, 2.0]).is_err());
        assert!(net.eval(&[f64::NAN]).is_err());
    }
}
