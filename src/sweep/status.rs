//! The outcome of one point of a sweep as a small integer code, so that a sweep of many points
//! stores it in one array and one failing point never stops the others.
//!
//! The failure names are those of the single-run binding (`max_steps`, `step_size`, ...), so a
//! user who knows `simulate`'s errors reads a sweep's status column without a new vocabulary.

use crate::ode::FailureKind;

/// How one point of a sweep ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PointStatus {
    /// The run reached the end of the span; every measure is computed.
    Ok,
    /// More than `max_steps` steps were needed (Hairer's `IDID = -2`).
    MaxSteps,
    /// The step size became negligible (`IDID = -3`).
    StepSize,
    /// The stiffness test fired with `stop_on_stiffness` set (`IDID = -4`).
    Stiff,
    /// The right-hand side produced a non-finite value.
    NonFinite,
    /// The state reached a singular configuration (a bob on its repelling body, a spring of zero
    /// length).
    Singular,
    /// The sweep was cancelled before or while this point ran.
    Interrupted,
    /// The point's parameters or initial state are invalid.
    Invalid,
    /// A bug: the point's run panicked (the panic is caught, the other points go on).
    Internal,
}

impl PointStatus {
    /// Every status, in code order (`ALL[i].code() == i`).
    pub const ALL: [PointStatus; 9] = [
        Self::Ok,
        Self::MaxSteps,
        Self::StepSize,
        Self::Stiff,
        Self::NonFinite,
        Self::Singular,
        Self::Interrupted,
        Self::Invalid,
        Self::Internal,
    ];

    /// The stored code: `0` for [`PointStatus::Ok`], positive for every failure.
    pub fn code(self) -> i8 {
        match self {
            Self::Ok => 0,
            Self::MaxSteps => 1,
            Self::StepSize => 2,
            Self::Stiff => 3,
            Self::NonFinite => 4,
            Self::Singular => 5,
            Self::Interrupted => 6,
            Self::Invalid => 7,
            Self::Internal => 8,
        }
    }

    /// The status with code `code`, if any.
    pub fn from_code(code: i8) -> Option<Self> {
        usize::try_from(code)
            .ok()
            .and_then(|i| Self::ALL.get(i).copied())
    }

    /// A short lowercase name (`"ok"`, `"max_steps"`, ...), as in the single-run binding.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::MaxSteps => "max_steps",
            Self::StepSize => "step_size",
            Self::Stiff => "stiff",
            Self::NonFinite => "non_finite",
            Self::Singular => "singular",
            Self::Interrupted => "interrupted",
            Self::Invalid => "invalid",
            Self::Internal => "internal",
        }
    }

    /// The status of a run that failed with `kind`.
    pub fn from_failure(kind: &FailureKind) -> Self {
        match kind {
            FailureKind::MaxSteps { .. } => Self::MaxSteps,
            FailureKind::StepSizeUnderflow { .. } => Self::StepSize,
            FailureKind::Stiff => Self::Stiff,
            FailureKind::NonFinite => Self::NonFinite,
            FailureKind::Singular(_) => Self::Singular,
            FailureKind::Interrupted => Self::Interrupted,
        }
    }

    /// Whether the point finished and its measures are valid.
    pub fn is_ok(self) -> bool {
        self == Self::Ok
    }
}
