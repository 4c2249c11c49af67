//! The problem file's sections, one struct each. Every field carries its unit in its name and
//! says where its default comes from (Table 1 of the paper or an assumption of
//! docs/model.md "Assumed values").

use serde::{Deserialize, Serialize};

/// The rotor assembly (rotor mass plus the spinning parts fixed to it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// `m_r` (kg): rotor mass, without the sleeve. Table 1: 5.
    pub mass_kg: f64,
    /// `J_r` (kg m^2): polar inertia of the rotor assembly (rotor and sleeve). Table 1: 0.005.
    pub polar_inertia_kg_m2: f64,
    /// `e_r` (m): mass-centre eccentricity. docs/model.md "Assumed values" assumption: 10 um.
    pub eccentricity_m: f64,
    /// Spin speed while levitated, i.e. at the drop (rpm). Negative spins the other way.
    /// The paper's studies: 20000 and 30000.
    pub speed_rpm: f64,
    /// `T_br` (N m): constant braking torque on the rotor from the drop on, against its spin
    /// (the motor braking the machine down), its sign ramped over
    /// `catcher_bearing.drag_sign_speed_rad_per_s` so that it vanishes at rest
    /// (docs/model.md, "Braking"). Default 0: no brake, the paper's spin-down.
    #[serde(default)]
    pub brake_torque_n_m: f64,
}

/// The sleeve that carries the buffer and touches the catcher bearing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sleeve {
    /// `m_s` (kg): sleeve mass. Table 1: 0.5.
    pub mass_kg: f64,
    /// `c` (m): radial clearance between sleeve and CB inner race. Table 1: 0.125 mm.
    pub race_clearance_m: f64,
}

/// The elastic buffer between rotor and sleeve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Buffer {
    /// `K_f` (N/m): buffer stiffness, the main design variable.
    pub stiffness_n_per_m: f64,
    /// `C_f` (N s/m): buffer damping, the second design variable. Table 1: 1500.
    pub damping_n_s_per_m: f64,
    /// `s` (m): radial clearance between rotor and sleeve (the buffer's hard stop). Table 1: 0.2 mm.
    pub rotor_clearance_m: f64,
}

/// The active magnetic bearing while it works.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Amb {
    /// `K_mb` (N/m): AMB support stiffness. Table 1: 2e6.
    pub stiffness_n_per_m: f64,
    /// `C_mb` (N s/m): AMB support damping. Table 1: 15e3.
    pub damping_n_s_per_m: f64,
    /// Radial air gap between rotor and AMB stator (m), for orbit checks. docs/model.md "Assumed values": 0.5 mm.
    pub air_gap_m: f64,
    /// Angle of the rotor's orbit past its lowest point at which the AMBs are cut (deg, in the
    /// spin sense). Default 0: the paper's drop at the lowest point. A robustness scenario.
    #[serde(default)]
    pub drop_phase_deg: f64,
}

/// The catcher bearings (deep-groove ball bearings, lumped into one plane).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatcherBearing {
    /// `n_cb`: bearings acting in parallel (the factor 2 of eqs. 5-7). Paper: 2.
    pub count: u32,
    /// `d_i` (m): inner-race bore diameter. Table 1: 25 mm.
    pub bore_diameter_m: f64,
    /// `d_e` (m): outer diameter. Table 1: 42 mm.
    pub outer_diameter_m: f64,
    /// `B` (m): bearing width. Table 1: 9 mm.
    pub width_m: f64,
    /// `d_m` (m): pitch diameter. Table 1: 33.5 mm.
    pub pitch_diameter_m: f64,
    /// `Z`: number of balls. Table 1: 12.
    pub ball_count: u32,
    /// `D_b` (m): ball diameter. docs/model.md "Assumed values": 4.762 mm (3/16 in, 61905 size).
    pub ball_diameter_m: f64,
    /// `f`: inner and outer race conformity (groove radius / ball diameter). Table 1: 0.52.
    pub conformity: f64,
    /// `gamma_r` (m): radial internal clearance. docs/model.md "Assumed values": 2.5 um (Table 1's 5 um is diametral).
    pub radial_clearance_m: f64,
    /// `E` (Pa): Young's modulus of balls and races. Table 1: 207 GPa.
    pub youngs_modulus_pa: f64,
    /// `nu`: Poisson's ratio. Table 1: 0.3.
    pub poisson_ratio: f64,
    /// `K_n` (N/m^1.5): ball-race contact stiffness; computed from the geometry (docs/model.md "Catcher bearing")
    /// when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball_stiffness_n_per_m1_5: Option<f64>,
    /// Angular offset of the first ball (deg), added to `psi_i`. Default 0 (a ball at the bottom).
    pub ball_offset_deg: f64,
    /// `m_b` (kg): inner-race mass. Table 1: 0.02.
    pub race_mass_kg: f64,
    /// `J_b` (kg m^2): inner-race polar inertia. Table 1: 1e-4.
    pub race_inertia_kg_m2: f64,
    /// `C_b` (N s/m): support damping of the inner race. Table 1: 200.
    pub damping_n_s_per_m: f64,
    /// `C_0` (N): static load rating of one bearing, for the overload flag. docs/model.md "Assumed values": 4.3 kN.
    pub static_load_rating_n: f64,
    /// `C` (N): basic dynamic load rating of one bearing (ISO 281), for the fatigue estimate
    /// of the drops the bearing survives; that estimate is not made when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic_load_rating_n: Option<f64>,
    /// Palmgren load factor `f_l`. docs/model.md "Assumed values": 0.001.
    pub palmgren_f_l: f64,
    /// Palmgren lubrication factor `f_0`. docs/model.md "Assumed values": 2.0.
    pub palmgren_f_0: f64,
    /// `nu_0` (cSt): lubricant kinematic viscosity. Table 1: 25.
    pub oil_viscosity_cst: f64,
    /// Race speed (rad/s) over which the drag torque's sign is ramped, so it is 0 at rest
    /// (docs/model.md "Catcher bearing"). Default 0.01.
    pub drag_sign_speed_rad_per_s: f64,
}

/// The two penalty contacts and the friction at the sleeve - inner race contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contact {
    /// `K_c` (N/m^(10/9)): contact stiffness of both contacts. Table 1: 5e8.
    pub stiffness_n_per_m10_9: f64,
    /// `alpha` (s/m): contact damping parameter of eq. 10. Table 1: 0.08.
    pub damping_alpha_s_per_m: f64,
    /// `mu_d`: dynamic (sliding) friction coefficient. Table 1: 0.2.
    pub friction_dynamic: f64,
    /// `mu_s`: static friction coefficient, `>= mu_d`. Table 1: 0.3.
    pub friction_static: f64,
    /// Half-width of the stick window of the stick-slip law (m/s). Default 1e-3.
    pub stick_window_m_per_s: f64,
    /// `v_reg` of the regularised law `tanh(v_slip / v_reg)` (m/s). Default 1e-2.
    pub regularisation_speed_m_per_s: f64,
    /// Penetration beyond which the contact law is flagged out of range (m). docs/model.md "Catcher bearing": 10 um.
    pub penetration_limit_m: f64,
}

/// Friction law at the sleeve - inner race contact (docs/model.md "Friction").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionLaw {
    /// Karnopp-style stick-slip with the paper's rolling force (eqs. 14-16). The paper's choice.
    #[default]
    StickSlip,
    /// `mu_d F_n tanh(v_slip / v_reg)`: smooth, common in the rotor-drop literature.
    Regularised,
}

/// Which motions enter the slip velocity (docs/model.md "Friction").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlipKinematics {
    /// `R_s theta_r' - R_b theta_b'`: the paper's eq. 15.
    #[default]
    SpinOnly,
    /// Adds the whirl motion `(p_s' - p_b') . t`.
    Full,
}

/// Form of the catcher bearing's ball force (docs/model.md "Catcher bearing").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BearingForm {
    /// The paper's eq. 7: directional stiffnesses times the race displacement.
    #[default]
    PaperLinearised,
    /// Each loaded ball pushes with `K_n zeta^1.5` along its own line; conservative.
    Hertz,
}

/// Whether the rotor carries an elastic buffer and a sleeve.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BufferKind {
    /// Rotor, buffer and sleeve: the paper's new structure.
    #[default]
    Elastic,
    /// No buffer: the sleeve is merged into the rotor (the paper's Fig. 6).
    None,
}

/// Which rotor model carries the machine.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorKind {
    /// One plane: the paper's rotor, sleeve and lumped catcher bearings (docs/model.md).
    #[default]
    Planar,
    /// A rigid rotor with gyroscopics on two bearing planes, from `[two_plane]`
    /// (docs/model.md, "Two bearing planes").
    TwoPlane,
    /// A finite-element shaft with discs, on AMBs at its nodes, from `[flexible]`
    /// (docs/model.md, "Flexible rotor").
    Flexible,
}

impl RotorKind {
    /// The model's name as a problem file writes it (`model.rotor`).
    pub fn name(self) -> &'static str {
        match self {
            RotorKind::Planar => "planar",
            RotorKind::TwoPlane => "two_plane",
            RotorKind::Flexible => "flexible",
        }
    }
}

/// Model options: the paper's choices are the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelOptions {
    /// Rotor model: `planar` (the paper's, the default), `two_plane` or `flexible`.
    #[serde(default, skip_serializing_if = "is_planar")]
    pub rotor: RotorKind,
    /// Friction law at the sleeve - race contact.
    #[serde(default)]
    pub friction: FrictionLaw,
    /// Slip kinematics of the friction law.
    #[serde(default)]
    pub slip: SlipKinematics,
    /// Catcher-bearing ball force form.
    #[serde(default)]
    pub catcher_bearing: BearingForm,
    /// Buffer present or not.
    #[serde(default)]
    pub buffer: BufferKind,
    /// Apply gravity to the inner race (left out by the paper; 0.2 N).
    #[serde(default)]
    pub race_gravity: bool,
    /// `g` (m/s^2), along `+X` (down).
    pub gravity_m_per_s2: f64,
}

/// Leaves the default rotor out of the serialised problem, so that the hashes of existing
/// results files stay valid.
fn is_planar(kind: &RotorKind) -> bool {
    *kind == RotorKind::Planar
}

/// Integration and output settings of one drop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated time after the AMBs fail (s). docs/model.md "Assumed values": 0.1.
    pub duration_s: f64,
    /// Relative tolerance of the embedded Runge-Kutta pair.
    pub rtol: f64,
    /// Absolute tolerance on positions (m).
    pub atol_position_m: f64,
    /// Absolute tolerance on spin angles (rad).
    pub atol_angle_rad: f64,
    /// Absolute tolerance on velocities (m/s).
    pub atol_velocity_m_per_s: f64,
    /// Absolute tolerance on spin speeds (rad/s).
    pub atol_spin_rad_per_s: f64,
    /// Largest step the integrator may take (s).
    pub max_step_s: f64,
    /// Step size below which the step is taken to have collapsed (s).
    pub min_step_s: f64,
    /// Interval of the sampled time history (s); independent of the step size.
    pub output_interval_s: f64,
    /// Accepted plus rejected steps after which the drop is abandoned.
    pub max_steps: u64,
    /// What a drop does when its own figures may not be converged (docs/accuracy.md).
    #[serde(default)]
    pub accuracy_guard: AccuracyGuard,
    /// Where the run ends: after `duration_s`, or when the rotor comes to rest.
    #[serde(default)]
    pub until: Until,
    /// Rotor speed (rpm, magnitude) at which a spin-down counts as at rest. Default 100.
    #[serde(default = "default_rest_speed_rpm")]
    pub rest_speed_rpm: f64,
    /// Longest stretch of a spin-down the averaged model takes between two full-dynamics
    /// checks (s). Default 2.
    #[serde(default = "default_check_interval_s")]
    pub check_interval_s: f64,
}

fn default_rest_speed_rpm() -> f64 {
    100.0
}

fn default_check_interval_s() -> f64 {
    2.0
}

/// Where a run ends (docs/model.md, "Spin-down").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Until {
    /// After `simulation.duration_s`: the drop alone.
    #[default]
    Duration,
    /// The drop, then the spin-down until the rotor falls to `simulation.rest_speed_rpm`.
    Rest,
}

impl Simulation {
    /// These settings with every tolerance and the step floor times `scale`: the one way a
    /// convergence check, the accuracy guard and the accuracy studies tighten a drop.
    pub fn scaled(&self, scale: f64) -> Simulation {
        Simulation {
            rtol: self.rtol * scale,
            atol_position_m: self.atol_position_m * scale,
            atol_angle_rad: self.atol_angle_rad * scale,
            atol_velocity_m_per_s: self.atol_velocity_m_per_s * scale,
            atol_spin_rad_per_s: self.atol_spin_rad_per_s * scale,
            min_step_s: self.min_step_s * scale,
            ..self.clone()
        }
    }
}

/// What a drop does when its peak force or whirl class may not be converged at the given
/// tolerances (docs/accuracy.md).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AccuracyGuard {
    /// Re-run with every tolerance 10x tighter, and 100x when the two disagree; a drop the
    /// tight runs cannot settle is reported `numerically_uncertain`.
    #[default]
    Rerun,
    /// Trust the run at the given tolerances: the behaviour before the guard, for
    /// comparisons and for converged reference runs.
    Off,
}

/// Windows and thresholds of the drop metrics (docs/model.md "Metrics and whirl classes").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsOptions {
    /// Window after the first full-weight contact in which the first-impact peak is taken (s).
    pub first_impact_window_s: f64,
    /// Contact episodes closer than this are one impact (s).
    pub impact_merge_window_s: f64,
    /// Trailing fraction of the run over which the whirl is classified. docs/model.md "Metrics and whirl classes": 0.5.
    pub whirl_window_fraction: f64,
}
