//! Lumped heating of the catcher bearing's inner races and of the sleeve: two nodes, each a
//! heat capacity with a conductance to the housing (race) or the rotor (sleeve), heated by
//! the friction and drag the energy account integrates (docs/model.md, "Heat").

use super::energy::Powers;
use crate::problem::Problem;

/// One lumped node: heat capacity, conductance to its sink at the starting temperature, and
/// its temperature rise over that.
#[derive(Debug, Clone, Copy)]
struct Node {
    capacity: f64,
    conductance: f64,
    rise: f64,
}

impl Node {
    /// Advances by `h` (s) under the heat `q` (J) the step brought in, spread evenly over it:
    /// the exact response `C T' = q / h - G T` of a constant input.
    fn step(&mut self, h: f64, q: f64) {
        let x = h * self.conductance / self.capacity;
        if x == 0.0 {
            // Insulated, or a step of no length (the drop's start).
            self.rise += q / self.capacity;
        } else {
            let fraction = -(-x).exp_m1();
            self.rise = self.rise * (1.0 - fraction) + q / h / self.conductance * fraction;
        }
    }
}

/// The heat (J) a step of `h` (s) at constant power brings a node of capacity `capacity`
/// (J/K) and conductance `conductance` (W/K) that takes it from the rise `from` to `to` (K):
/// [`Thermal::step`]'s node response inverted, so that a run's temperature curve gives back
/// the heat behind it.
pub fn heat_of_step(capacity: f64, conductance: f64, from: f64, to: f64, h: f64) -> f64 {
    let x = h * conductance / capacity;
    if x == 0.0 {
        capacity * (to - from)
    } else {
        let fraction = -(-x).exp_m1();
        (to - from * (1.0 - fraction)) / fraction * conductance * h
    }
}

/// The temperature figures of a drop.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Heating {
    /// Largest race temperature rise (K).
    pub max_race_rise_k: f64,
    /// Largest sleeve temperature rise (K).
    pub max_sleeve_rise_k: f64,
    /// Smallest sleeve - race clearance change from thermal growth (m; negative: it closes).
    pub min_race_clearance_change_m: f64,
    /// Largest loss of the bearing's radial internal clearance from the inner race's growth
    /// (m, positive).
    pub max_internal_clearance_loss_m: f64,
}

/// The two nodes of a drop and their extremes.
#[derive(Debug, Clone, Copy)]
pub struct Thermal {
    race: Node,
    sleeve: Node,
    sleeve_share: f64,
    expansion: f64,
    bore_radius: f64,
    sleeve_radius: f64,
    raceway_radius: f64,
    heating: Heating,
}

impl Thermal {
    /// Both nodes at their sinks' temperature, for a drop of `problem`.
    pub fn new(problem: &Problem) -> Self {
        let th = &problem.thermal;
        let cb = &problem.catcher_bearing;
        let bore_radius = cb.bore_diameter_m / 2.0;
        Thermal {
            race: Node {
                capacity: th.race_heat_capacity_j_per_k,
                conductance: th.race_conductance_w_per_k,
                rise: 0.0,
            },
            sleeve: Node {
                capacity: th.sleeve_heat_capacity_j_per_k,
                conductance: th.sleeve_conductance_w_per_k,
                rise: 0.0,
            },
            sleeve_share: th.sleeve_heat_share,
            expansion: th.expansion_per_k,
            bore_radius,
            sleeve_radius: bore_radius - problem.sleeve.race_clearance_m,
            raceway_radius: (cb.pitch_diameter_m - cb.ball_diameter_m) / 2.0,
            heating: Heating::default(),
        }
    }

    /// Takes in a step of `h` (s) whose energy account is `work` (J per mechanism): the
    /// sleeve takes its share of the friction heat, the races the rest and the drag.
    pub fn step(&mut self, h: f64, work: &Powers) {
        let friction = work.friction.max(0.0);
        self.race
            .step(h, (1.0 - self.sleeve_share) * friction + work.drag.max(0.0));
        self.sleeve.step(h, self.sleeve_share * friction);
        let (race, sleeve) = (self.race.rise, self.sleeve.rise);
        let h = &mut self.heating;
        h.max_race_rise_k = h.max_race_rise_k.max(race);
        h.max_sleeve_rise_k = h.max_sleeve_rise_k.max(sleeve);
        // The race's bore grows away from the sleeve, the sleeve grows towards it.
        let change = self.expansion * (self.bore_radius * race - self.sleeve_radius * sleeve);
        h.min_race_clearance_change_m = h.min_race_clearance_change_m.min(change);
        h.max_internal_clearance_loss_m = h
            .max_internal_clearance_loss_m
            .max(self.expansion * self.raceway_radius * race);
    }

    /// The race and sleeve temperature rises now (K).
    pub fn rises(&self) -> (f64, f64) {
        (self.race.rise, self.sleeve.rise)
    }

    /// The extremes so far.
    pub fn heating(&self) -> Heating {
        self.heating
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_node_under_constant_heat_follows_the_exponential_approach() {
        // C = 18.4 J/K, G = 1 W/K, P = 260 W: T(t) = P/G (1 - exp(-G t / C)), in uneven steps.
        let (c, g, p) = (18.4, 1.0, 260.0);
        let mut node = Node {
            capacity: c,
            conductance: g,
            rise: 0.0,
        };
        let mut t = 0.0;
        for i in 0..2000 {
            let h = 1e-3 * (1.0 + (i % 7) as f64);
            node.step(h, p * h);
            t += h;
            let exact = p / g * (1.0 - (-g * t / c).exp());
            assert!(
                (node.rise - exact).abs() < 1e-10 * exact,
                "t = {t}: {} vs {exact}",
                node.rise
            );
        }
    }

    #[test]
    fn the_heat_of_a_step_is_what_the_node_took_in() {
        for (g, q) in [(1.0, 26.0), (100.0, 520.0), (0.0, 3.0)] {
            let mut node = Node {
                capacity: 18.4,
                conductance: g,
                rise: 40.0,
            };
            node.step(0.1, q);
            let back = heat_of_step(18.4, g, 40.0, node.rise, 0.1);
            assert!(
                (back - q).abs() < 1e-9 * q,
                "{g} W/K: {back} J against {q} J"
            );
        }
    }

    #[test]
    fn an_insulated_node_stores_all_its_heat() {
        let mut node = Node {
            capacity: 230.0,
            conductance: 0.0,
            rise: 0.0,
        };
        for _ in 0..100 {
            node.step(1e-3, 2.3);
        }
        assert!((node.rise - 1.0).abs() < 1e-12, "{}", node.rise);
    }
}
