//! A scenario: named overrides of problem keys that a design is run under (a speed, a load
//! case, a drop phase).

/// A named set of fixed problem settings every design or grid point is run under.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name written in the `scenario` column of results.
    pub label: String,
    /// Problem keys this scenario sets, applied together with the design or grid values.
    pub overrides: Vec<(String, f64)>,
}

impl Scenario {
    /// A scenario that changes nothing, for problems that define none.
    pub fn nominal() -> Scenario {
        Scenario {
            label: "nominal".to_string(),
            overrides: Vec::new(),
        }
    }
}
