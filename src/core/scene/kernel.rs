//! The photon density kernel a scene asks for (`render.kernel`): the choice and its names in
//! the scene format. Its weights and normalisation belong to the photon mapper
//! (`integrator::photon::kernel`).

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kernel {
    /// Every photon in the disk counts the same.
    Uniform,
    /// Jensen's cone filter, w = 1 - d / r.
    Cone,
    /// Jensen's Gaussian, w = alpha (1 - (1 - exp(-beta d^2 / 2r^2)) / (1 - exp(-beta))).
    Gaussian,
}

impl Kernel {
    pub const ALL: [Kernel; 3] = [Kernel::Uniform, Kernel::Cone, Kernel::Gaussian];
    /// The names in the scene format, in the order of [`Kernel::ALL`].
    pub const NAMES: &[&str] = &["uniform", "cone", "gaussian"];

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn parse(s: &str) -> Option<Kernel> {
        Kernel::ALL.into_iter().find(|k| k.name() == s)
    }
}
