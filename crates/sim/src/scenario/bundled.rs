//! The scenarios shipped with the binary.

/// The scenarios shipped with the binary: `(name, TOML text)`.
pub const BUNDLED: &[(&str, &str)] = &[
    (
        "fig3_03a_line4_antipodal_optimal",
        include_str!("../../scenarios/fig3_03a_line4_antipodal_optimal.toml"),
    ),
    (
        "fig3_03b_line4_antipodal_trace",
        include_str!("../../scenarios/fig3_03b_line4_antipodal_trace.toml"),
    ),
    (
        "fig3_06_complete3_trace_adaptive",
        include_str!("../../scenarios/fig3_06_complete3_trace_adaptive.toml"),
    ),
    (
        "fig3_08_line3_trace_robust",
        include_str!("../../scenarios/fig3_08_line3_trace_robust.toml"),
    ),
    (
        "fig3_09_line3_trace_robust_tight",
        include_str!("../../scenarios/fig3_09_line3_trace_robust_tight.toml"),
    ),
    (
        "fig3_10b_star13_optimal_adaptive",
        include_str!("../../scenarios/fig3_10b_star13_optimal_adaptive.toml"),
    ),
    (
        "fig3_11_tree13_optimal_adaptive",
        include_str!("../../scenarios/fig3_11_tree13_optimal_adaptive.toml"),
    ),
    (
        "fig3_13_tree13_robust_sign",
        include_str!("../../scenarios/fig3_13_tree13_robust_sign.toml"),
    ),
    (
        "fig3_14a_line6_robust_smooth",
        include_str!("../../scenarios/fig3_14a_line6_robust_smooth.toml"),
    ),
    (
        "fig3_14b_line6_robust_smooth_tight",
        include_str!("../../scenarios/fig3_14b_line6_robust_smooth_tight.toml"),
    ),
    (
        "tracking_fuel_depletion",
        include_str!("../../scenarios/tracking_fuel_depletion.toml"),
    ),
    (
        "tracking_fuel_depletion_gradient",
        include_str!("../../scenarios/tracking_fuel_depletion_gradient.toml"),
    ),
    (
        "tracking_fuel_depletion_sigma",
        include_str!("../../scenarios/tracking_fuel_depletion_sigma.toml"),
    ),
    (
        "tracking_moving_mass",
        include_str!("../../scenarios/tracking_moving_mass.toml"),
    ),
    (
        "consensus_ring6_single_integrators",
        include_str!("../../scenarios/consensus_ring6_single_integrators.toml"),
    ),
    (
        "unicycles_circle4",
        include_str!("../../scenarios/unicycles_circle4.toml"),
    ),
    (
        "loc4_lines_consensus",
        include_str!("../../scenarios/loc4_lines_consensus.toml"),
    ),
    (
        "loc4_lines_selfish",
        include_str!("../../scenarios/loc4_lines_selfish.toml"),
    ),
    (
        "loc4_lines_consensus_drop20",
        include_str!("../../scenarios/loc4_lines_consensus_drop20.toml"),
    ),
    (
        "loc4_lines_two_time_scale",
        include_str!("../../scenarios/loc4_lines_two_time_scale.toml"),
    ),
    (
        "loc4_recorded_data",
        include_str!("../../scenarios/loc4_recorded_data.toml"),
    ),
    (
        "drift4_circles_source",
        include_str!("../../scenarios/drift4_circles_source.toml"),
    ),
    (
        "loc4_space_circles_consensus",
        include_str!("../../scenarios/loc4_space_circles_consensus.toml"),
    ),
    (
        "fig4_08_unicycles2_rendezvous_seeking",
        include_str!("../../scenarios/fig4_08_unicycles2_rendezvous_seeking.toml"),
    ),
    (
        "fig4_09_unicycles2_blind_agent",
        include_str!("../../scenarios/fig4_09_unicycles2_blind_agent.toml"),
    ),
    (
        "fig4_11_unicycles2_sensor_centre_derivative",
        include_str!("../../scenarios/fig4_11_unicycles2_sensor_centre_derivative.toml"),
    ),
    (
        "fig4_12_unicycles2_formation",
        include_str!("../../scenarios/fig4_12_unicycles2_formation.toml"),
    ),
    (
        "fig4_13_unicycles3_line_formation",
        include_str!("../../scenarios/fig4_13_unicycles3_line_formation.toml"),
    ),
    (
        "eq4_128_unicycle_orbit",
        include_str!("../../scenarios/eq4_128_unicycle_orbit.toml"),
    ),
    (
        "fig4_14_spatial3_formation",
        include_str!("../../scenarios/fig4_14_spatial3_formation.toml"),
    ),
    (
        "eq4_112_split_dithers_adaptive",
        include_str!("../../scenarios/eq4_112_split_dithers_adaptive.toml"),
    ),
    (
        "eq4_117_split_dithers_gradient",
        include_str!("../../scenarios/eq4_117_split_dithers_gradient.toml"),
    ),
    (
        "fig4_19_camouflage_seeking",
        include_str!("../../scenarios/fig4_19_camouflage_seeking.toml"),
    ),
    (
        "fig4_23_camouflage_spatial",
        include_str!("../../scenarios/fig4_23_camouflage_spatial.toml"),
    ),
    (
        "newton_two_plumes",
        include_str!("../../scenarios/newton_two_plumes.toml"),
    ),
    (
        "fig5_02_diamond6_formation",
        include_str!("../../scenarios/fig5_02_diamond6_formation.toml"),
    ),
    (
        "fig5_03_cube8_formation",
        include_str!("../../scenarios/fig5_03_cube8_formation.toml"),
    ),
    // Designs its gain by LMI when it is read.
    #[cfg(feature = "synthesis")]
    (
        "lti_robust_consensus6",
        include_str!("../../scenarios/lti_robust_consensus6.toml"),
    ),
];

/// Short names of bundled scenarios: `(alias, name)`.
pub const ALIASES: &[(&str, &str)] = &[
    ("tree13", "fig3_11_tree13_optimal_adaptive"),
    ("star13", "fig3_10b_star13_optimal_adaptive"),
];

/// A bundled scenario by name or alias, with or without a directory and `.toml`
/// (so `scenarios/fig3_11_tree13_optimal_adaptive.toml` resolves from any directory).
///
/// # Examples
/// ```
/// use formation_sim::scenario::bundled;
/// assert!(bundled("tree13").is_some());
/// assert_eq!(bundled("scenarios/tree13.toml"), bundled("fig3_11_tree13_optimal_adaptive"));
/// assert!(bundled("no-such").is_none());
/// ```
pub fn bundled(name: &str) -> Option<&'static str> {
    let file = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let stem = file.strip_suffix(".toml").unwrap_or(file);
    let stem = ALIASES
        .iter()
        .find(|(a, _)| *a == stem)
        .map_or(stem, |(_, n)| *n);
    BUNDLED.iter().find(|(n, _)| *n == stem).map(|(_, t)| *t)
}
