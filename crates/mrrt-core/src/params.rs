//! Parameter declarations: every planner's configuration is declared once, with meaning,
//! unit, default and range, and the CLI, the Python API and the benchmark read the same
//! declaration (OMPL's `declareParam`).

use crate::geometry::Real;
use serde::Serialize;
use serde_json::Value;
use std::borrow::Cow;

/// A bad parameter: which one, and what is allowed. Each variant carries the field it is
/// about ([`ParameterError::name`]); its message is one line, `field: what is wrong and what is
/// allowed`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParameterError {
    /// No parameter of that name.
    #[error("{name}: unknown parameter{}; known: {}{}", owner.as_ref().map_or(String::new(), |o| format!(" for {o}")), known.join(", "), also.as_ref().map_or(String::new(), AlsoKnown::to_string))]
    UnknownName {
        /// The name given.
        name: String,
        /// Whose parameters were searched (a planner, or a tool such as `wsn`); `None` for
        /// one configuration on its own.
        owner: Option<String>,
        /// The names accepted.
        known: Vec<&'static str>,
        /// Where further accepted names are found.
        also: Option<AlsoKnown>,
    },
    /// A value of the wrong kind.
    #[error("{name}: expected {}, got {got}", kind_words(expected))]
    WrongKind {
        /// The parameter.
        name: String,
        /// The kind accepted (`float`, `int`, `bool`, `one of: ...`).
        expected: &'static str,
        /// The value given, as JSON.
        got: String,
    },
    /// A number that is NaN or infinite.
    #[error("{name}: must be a finite number, got {got}")]
    NotFinite {
        /// The parameter.
        name: String,
        /// The value given.
        got: Real,
    },
    /// A number outside the declared range.
    #[error("{name}: must be in [{}, {}], got {got}", bound(*min, "-inf"), bound(*max, "inf"))]
    OutOfRange {
        /// The parameter.
        name: String,
        /// Smallest allowed value (may be -inf).
        min: Real,
        /// Largest allowed value (may be inf).
        max: Real,
        /// The value given.
        got: Real,
    },
    /// A preset the planner does not have (the field is `preset`). A planner whose only
    /// preset is `default` has no presets to choose from.
    #[error("preset: {}", if known.len() < 2 { format!("{planner} has no presets") } else { format!("unknown preset {preset:?}; known: {}", known.join(", ")) })]
    UnknownPreset {
        /// The planner.
        planner: String,
        /// The preset given.
        preset: String,
        /// Its presets.
        known: Vec<&'static str>,
    },
    /// A planner name that is not declared (the field is `planner`).
    #[error("planner: unknown planner {given:?}; known: {}", known.join(", "))]
    UnknownPlanner {
        /// The name given.
        given: String,
        /// The planners.
        known: Vec<&'static str>,
    },
    /// A declared planner that cannot do what was asked (the field is `planner`).
    #[error("planner: {needs}")]
    UnfitPlanner {
        /// The planner given.
        planner: &'static str,
        /// What is needed instead.
        needs: &'static str,
    },
    /// A path argument that cannot be used (the field is `path`).
    #[error("path: {problem}")]
    InvalidPath {
        /// What is wrong with it.
        problem: &'static str,
    },
    /// Settings each in range whose combination cannot be honoured (the field is the first
    /// of `names`).
    #[error("{names}: {message}")]
    Conflict {
        /// The settings, comma-separated.
        names: &'static str,
        /// Why, and what to change.
        message: String,
    },
}

impl ParameterError {
    /// The field the error is about: the parameter, or `preset`, `planner` or `path`.
    pub fn name(&self) -> &str {
        match self {
            ParameterError::UnknownName { name, .. }
            | ParameterError::WrongKind { name, .. }
            | ParameterError::NotFinite { name, .. }
            | ParameterError::OutOfRange { name, .. } => name,
            ParameterError::UnknownPreset { .. } => "preset",
            ParameterError::UnknownPlanner { .. } | ParameterError::UnfitPlanner { .. } => {
                "planner"
            }
            ParameterError::InvalidPath { .. } => "path",
            ParameterError::Conflict { names, .. } => names.split(',').next().unwrap_or(names),
        }
    }
}

/// Where names accepted beside an [`ParameterError::UnknownName`]'s `known` list are found.
#[derive(Clone, Debug, PartialEq)]
pub enum AlsoKnown {
    /// Listed under a heading: `; simulation: a, b`.
    Listed {
        /// Whose they are.
        heading: &'static str,
        /// The names.
        names: Vec<&'static str>,
    },
    /// A planner's, which `mrrt params PLANNER` lists: ` and the M-RRT parameters ('mrrt
    /// params mrrt')`.
    Planner {
        /// The planner's title.
        title: &'static str,
        /// Its name.
        name: &'static str,
    },
}

impl std::fmt::Display for AlsoKnown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AlsoKnown::Listed { heading, names } => write!(f, "; {heading}: {}", names.join(", ")),
            AlsoKnown::Planner { title, name } => {
                write!(f, " and the {title} parameters ('mrrt params {name}')")
            }
        }
    }
}

fn bound(x: Real, infinite: &str) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        infinite.to_string()
    }
}

/// The declaration of one parameter, as tools list it.
#[derive(Clone, Debug, Serialize)]
pub struct ParamSpec {
    /// Name, as given to `--set name=value` or `plan(..., name=value)`.
    pub name: &'static str,
    /// Value kind: `float`, `int`, `bool`, or a description of the accepted values.
    pub kind: Cow<'static, str>,
    /// Default value.
    pub default: Value,
    /// Smallest allowed value (numeric parameters).
    pub min: Option<Real>,
    /// Largest allowed value (numeric parameters).
    pub max: Option<Real>,
    /// Unit (`m`, `s`, `rad`, or empty).
    pub unit: &'static str,
    /// What it means.
    pub doc: Cow<'static, str>,
}

/// A value a parameter can hold.
pub trait ParamValue: Sized + Clone {
    /// Kind, for [`ParamSpec::kind`].
    const KIND: &'static str;
    /// Parse from JSON (`None` when the JSON is of the wrong kind).
    fn from_json(v: &Value) -> Option<Self>;
    /// As JSON.
    fn to_json(&self) -> Value;
    /// The number to check against the declared range, if any.
    fn as_number(&self) -> Option<Real> {
        None
    }
}

/// A parameter kind (`float`, `int`, `bool`, `one of: ...`) in the words of a message.
fn kind_words(kind: &str) -> &str {
    match kind {
        "float" => "a number",
        "int" => "a whole number >= 0",
        "bool" => "true or false",
        k => k,
    }
}

impl ParamValue for Real {
    const KIND: &'static str = "float";
    fn from_json(v: &Value) -> Option<Self> {
        match v {
            Value::Number(n) => n.as_f64(),
            Value::String(s) => s.trim().parse().ok(),
            _ => None,
        }
    }
    fn to_json(&self) -> Value {
        serde_json::Number::from_f64(*self).map_or(Value::Null, Value::Number)
    }
    fn as_number(&self) -> Option<Real> {
        Some(*self)
    }
}

impl ParamValue for u64 {
    const KIND: &'static str = "int";
    fn from_json(v: &Value) -> Option<Self> {
        match v {
            Value::Number(n) => n.as_u64().or_else(|| {
                n.as_f64()
                    .filter(|f| f.fract() == 0.0 && *f >= 0.0 && *f < 1.8e19)
                    .map(|f| f as u64)
            }),
            Value::String(s) => s.trim().parse().ok(),
            _ => None,
        }
    }
    fn to_json(&self) -> Value {
        Value::from(*self)
    }
    fn as_number(&self) -> Option<Real> {
        Some(*self as Real)
    }
}

impl ParamValue for bool {
    const KIND: &'static str = "bool";
    fn from_json(v: &Value) -> Option<Self> {
        match v {
            Value::Bool(b) => Some(*b),
            Value::String(s) => match s.trim().to_ascii_lowercase().as_str() {
                "true" | "1" | "yes" | "on" => Some(true),
                "false" | "0" | "no" | "off" => Some(false),
                _ => None,
            },
            _ => None,
        }
    }
    fn to_json(&self) -> Value {
        Value::Bool(*self)
    }
}

/// Declares a configuration struct: documented fields, `Default`, the parameter table,
/// `set` from JSON and `validate` against the declared ranges — all from one list.
macro_rules! declare_config {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $(
                #[doc = $doc:literal]
                $field:ident : $ty:ty = $default:expr, unit $unit:literal, range [$min:expr, $max:expr];
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq)]
        pub struct $name {
            $(
                #[doc = $doc]
                #[doc = concat!("\n\nDefault `", stringify!($default), "`, unit `", $unit, "`, range [", stringify!($min), ", ", stringify!($max), "].")]
                pub $field: $ty,
            )*
        }

        impl Default for $name {
            fn default() -> Self {
                Self { $($field: $default,)* }
            }
        }

        impl $name {
            /// The declaration of every parameter, defaults included.
            pub fn specs() -> Vec<$crate::params::ParamSpec> {
                let d = Self::default();
                vec![$(
                    $crate::params::ParamSpec {
                        name: stringify!($field),
                        kind: std::borrow::Cow::Borrowed(<$ty as $crate::params::ParamValue>::KIND),
                        default: $crate::params::ParamValue::to_json(&d.$field),
                        min: finite_or_none($min as $crate::geometry::Real),
                        max: finite_or_none($max as $crate::geometry::Real),
                        unit: $unit,
                        doc: std::borrow::Cow::Borrowed($doc.trim()),
                    },
                )*]
            }

            /// Set one parameter from JSON; an unknown name or a value of the wrong kind or out
            /// of range is an error naming the parameter.
            pub fn set(&mut self, name: &str, value: &serde_json::Value) -> Result<(), $crate::params::ParameterError> {
                match name {
                    $(stringify!($field) => {
                        let v = <$ty as $crate::params::ParamValue>::from_json(value).ok_or_else(|| {
                            $crate::params::ParameterError::WrongKind {
                                name: name.to_string(),
                                expected: <$ty as $crate::params::ParamValue>::KIND,
                                got: value.to_string(),
                            }
                        })?;
                        check_range(name, $crate::params::ParamValue::as_number(&v), $min as $crate::geometry::Real, $max as $crate::geometry::Real)?;
                        self.$field = v;
                        Ok(())
                    })*
                    _ => Err($crate::params::ParameterError::UnknownName {
                        name: name.to_string(),
                        owner: None,
                        known: vec![$(stringify!($field)),*],
                        also: None,
                    }),
                }
            }

            /// Check every field against its declared range.
            pub fn validate(&self) -> Result<(), $crate::params::ParameterError> {
                $(check_range(stringify!($field), $crate::params::ParamValue::as_number(&self.$field), $min as $crate::geometry::Real, $max as $crate::geometry::Real)?;)*
                Ok(())
            }

            /// The configuration as a JSON object (for result files and benchmark records).
            pub fn to_json(&self) -> serde_json::Value {
                let mut m = serde_json::Map::new();
                $(m.insert(stringify!($field).to_string(), $crate::params::ParamValue::to_json(&self.$field));)*
                serde_json::Value::Object(m)
            }
        }
    };
}
pub(crate) use declare_config;

pub(crate) fn finite_or_none(x: Real) -> Option<Real> {
    x.is_finite().then_some(x)
}

pub(crate) fn check_range(
    name: &str,
    v: Option<Real>,
    min: Real,
    max: Real,
) -> Result<(), ParameterError> {
    match v {
        Some(got) if !got.is_finite() => Err(ParameterError::NotFinite {
            name: name.to_string(),
            got,
        }),
        Some(got) if got < min || got > max => Err(ParameterError::OutOfRange {
            name: name.to_string(),
            min,
            max,
            got,
        }),
        _ => Ok(()),
    }
}

/// Declares a string-valued choice parameter type.
macro_rules! declare_choice {
    ($(#[$meta:meta])* pub enum $name:ident { $($(#[doc = $doc:literal])* $var:ident = $text:literal),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $name { $($(#[doc = $doc])* $var,)* }

        impl $name {
            /// The name used in files and on the command line.
            pub fn as_str(&self) -> &'static str {
                match self { $($name::$var => $text,)* }
            }
        }

        impl $crate::params::ParamValue for $name {
            const KIND: &'static str = concat!("one of:", $(" ", $text),*);
            fn from_json(v: &serde_json::Value) -> Option<Self> {
                match v.as_str()?.trim() { $($text => Some($name::$var),)* _ => None }
            }
            fn to_json(&self) -> serde_json::Value {
                serde_json::Value::String(self.as_str().to_string())
            }
        }
    };
}
pub(crate) use declare_choice;

/// A width that is either given in metres or derived from the coverage density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Derived {
    /// A given value, metres.
    Given(Real),
    /// Derived from the obstacle coverage density (Eq. 2 for the initial width, Eq. 7 for the
    /// widening step).
    Density,
}

impl ParamValue for Derived {
    const KIND: &'static str = "float (metres) or \"density\"";
    fn from_json(v: &Value) -> Option<Self> {
        match v {
            Value::String(s) if s.trim() == "density" => Some(Derived::Density),
            other => Real::from_json(other).map(Derived::Given),
        }
    }
    fn to_json(&self) -> Value {
        match self {
            Derived::Given(x) => x.to_json(),
            Derived::Density => Value::String("density".into()),
        }
    }
    fn as_number(&self) -> Option<Real> {
        match self {
            Derived::Given(x) => Some(*x),
            Derived::Density => None,
        }
    }
}
