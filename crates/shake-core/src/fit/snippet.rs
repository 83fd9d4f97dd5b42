//! The model-file snippet of a fitted mount.
//!
//! A mount entry for `mounts:` with the fitted axial (w) rates and the fluid
//! part for the chosen areas. An axial test does not determine the mount's
//! position or its radial (u, v) rates: those are written as the
//! placeholders `X`, `Y`, `Z`, `K_U`, `K_V`, `C_U`, `C_V`, which are not
//! numbers, so a model that still holds them is refused at that field
//! instead of running with invented values. Numbers are written so that
//! YAML 1.1 parsers (PyYAML) read them as numbers too, by the model-file
//! writer's one number form: always with a decimal point, and a signed
//! exponent when there is one (`1.25e-10`, `200000.0`), each the shortest
//! text that reads back to the same double.

use super::MountFit;
use crate::error::one_line;
use crate::model_file::emit::number as yaml_number;

/// The snippet (see the module docs).
pub fn mount_yaml(fit: &MountFit, source: &str) -> String {
    let g = &fit.groups;
    let h = &fit.hydraulic;
    let f = &fit.data.frequency_hz;
    let n = |v: f64| yaml_number(v);
    let mut s = String::new();
    s.push_str(&format!(
        "# Hydraulic mount identified by shake fit-mount from {} ({} points, {}..{} Hz):\n",
        one_line(source),
        f.len(),
        f[0],
        f[f.len() - 1]
    ));
    s.push_str(&format!(
        "# RMS error {:.3} % in storage stiffness, {:.3} deg in loss angle.\n",
        fit.rms_storage_percent, fit.rms_loss_angle_deg
    ));
    for w in &fit.warnings {
        s.push_str(&format!("# warning: {}\n", one_line(w)));
    }
    s.push_str(
        "# Paste under `mounts:` and replace X, Y, Z (position, m) and K_U, K_V, C_U, C_V\n\
         # (radial rates, N/m and N s/m), which an axial test does not identify.\n",
    );
    s.push_str(&format!(
        "# Chosen, not fitted (they split the fit without changing K*): chamber ratio\n\
         # C_1/C_2 = {}, piston_area and track_area.\n",
        n(fit.chamber_ratio)
    ));
    s.push_str("- name: hem\n");
    s.push_str("  position: [X, Y, Z]\n");
    s.push_str(&format!("  stiffness: [K_U, K_V, {}]\n", n(g.k_w)));
    s.push_str(&format!("  damping: [C_U, C_V, {}]\n", n(g.c_w)));
    if g.eta_w > 0.0 {
        s.push_str(&format!("  loss_factor: [0.0, 0.0, {}]\n", n(g.eta_w)));
    }
    s.push_str(&format!(
        "  data_range_hz: [{}, {}]\n",
        n(f[0]),
        n(f[f.len() - 1])
    ));
    s.push_str("  hydraulic:\n");
    for (key, v) in h.fields() {
        s.push_str(&format!("    {key}: {}\n", n(v)));
    }
    s
}
