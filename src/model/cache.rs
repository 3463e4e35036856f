//! What a model keeps once computed (a model never changes after assembly).

use nalgebra::DMatrix;

/// What depends on the model alone and costs O(n³) or a mode search, computed once on first
/// use and kept (a model is never changed after assembly): the elastic modes of
/// [`super::Model::elastic_modes`] and the hereditary modes of
/// [`crate::frequency::complex_modes`] with the default [`crate::frequency::ModeSettings`].
/// `validate`'s settle rule asks both at every speed, `check` and the step rule ask the
/// elastic modes again; at 200 absorbers a mode search is about a second, at 1000 a minute.
#[derive(Debug, Clone, Default)]
pub(crate) struct ModelCache {
    pub(super) elastic: std::sync::OnceLock<(Vec<f64>, DMatrix<f64>)>,
    pub(crate) hereditary_modes: std::sync::OnceLock<Vec<crate::frequency::ComplexMode>>,
}
