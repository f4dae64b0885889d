/* The CIE tables embedded in the optics module (private to src/optics/).
 *
 * Row i is at λ = OPTICS_TABLE_FIRST_NM + i · OPTICS_TABLE_STEP_NM. Generated from the CSV
 * files in tests/data/ by tools/gen_cie_tables.py. */
#ifndef CAUSTICS_OPTICS_CIE_TABLES_H
#define CAUSTICS_OPTICS_CIE_TABLES_H

#define OPTICS_TABLE_FIRST_NM 380.0
#define OPTICS_TABLE_STEP_NM 5.0
#define OPTICS_TABLE_COUNT 81

/* CIE 1931 2° colour-matching functions x̄, ȳ, z̄. */
extern const double optics_cie1931_5nm[OPTICS_TABLE_COUNT][3];
/* CIE standard illuminant D65, relative spectral power (100 at 560 nm). */
extern const double optics_d65_5nm[OPTICS_TABLE_COUNT];

#endif
