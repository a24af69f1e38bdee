//! The elastic solid's numerical options as positional arguments, for the coupled examples.

use floe::elastic::{ClampModel, ElasticParams, GradientOrder};

/// `[GRADIENT=linear] [ALPHA=5] [CLAMP=particles]` from positional argument `first` on:
/// the reference gradient (`linear` or `quadratic`, [`GradientOrder`]), the hourglass
/// coefficient and the clamp model (`particles` or `face`, [`ClampModel`]) over the
/// default [`ElasticParams`].
pub fn params(first: usize) -> Result<ElasticParams<2>, String> {
    let gradient = match crate::common::arg(first, "GRADIENT", "linear".to_string())?.as_str() {
        "linear" => GradientOrder::Linear,
        "quadratic" => GradientOrder::Quadratic,
        other => return Err(format!("GRADIENT = '{other}': use linear or quadratic")),
    };
    let hourglass: f64 = crate::common::arg(first + 1, "ALPHA", 5.0)?;
    let clamp = match crate::common::arg(first + 2, "CLAMP", "particles".to_string())?.as_str() {
        "particles" => ClampModel::Particles,
        "face" => ClampModel::Face,
        other => return Err(format!("CLAMP = '{other}': use particles or face")),
    };
    Ok(ElasticParams {
        gradient,
        hourglass,
        clamp,
        ..ElasticParams::default()
    })
}
