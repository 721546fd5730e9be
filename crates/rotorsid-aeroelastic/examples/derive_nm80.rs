//! Derive the NM80-class structural table and print it as CSV with the
//! derivation's factors and frequencies (regenerates `data/nm80/structure.csv`:
//! `cargo run -p rotorsid-aeroelastic --example derive_nm80 > data/nm80/structure.csv`).

fn main() {
    let d = rotorsid_aeroelastic::catalogue::derive_nm80_structure().expect("derivation");
    let comment = format!(
        "NM80-class blade derived from the NREL 5-MW blade (docs/nm80-blade.md): span scale {:.6}, \
         mass exponent d = {:.6}, mass factor c = {:.6}, stiffness factors flap {:.6} edge {:.6} torsion {:.6}; \
         3-element super-element model at standstill: NREL first flap {:.4} Hz edge {:.4} Hz torsion {:.4} Hz; \
         derived first flap {:.4} Hz edge {:.4} Hz torsion {:.4} Hz",
        d.span_scale,
        d.mass_exponent,
        d.mass_factor,
        d.stiffness_factors[0],
        d.stiffness_factors[1],
        d.stiffness_factors[2],
        d.nrel_frequencies.flap_hz,
        d.nrel_frequencies.edge_hz,
        d.nrel_frequencies.torsion_hz,
        d.derived_frequencies.flap_hz,
        d.derived_frequencies.edge_hz,
        d.derived_frequencies.torsion_hz,
    );
    print!("{}", rotorsid_blade::structure_csv(&d.table, &comment));
}
