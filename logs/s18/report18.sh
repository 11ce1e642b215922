#!/usr/bin/env bash
cd /work/main
/usr/bin/python3 scripts/lab_rows_report.py --dir data/tables_lab \
  --reference seeds10_labels_kept_shift_min_5,seeds10_images_kept_shift_min_5 \
  --against seeds10_phrased_shift_min_5,seeds10_init_shift_min_5 \
  --against-json docs/results/lab/init_shift_min_development.json docs/results/lab/phrased_shift_min_development.json \
  --json docs/results/lab/synthesis_parts_development.json \
  --what "Lab log entry 18 (development range, ten training seeds, 20 episodes per task): which part of the fixed synthesis costs. seeds10_labels_kept_shift_min_5 = entry 17's FT-NCFM 5 % coreset (pipeline guide 7cc63b043acf58a2, refined weights, shift_min mapping) with --synthesize-actions false (recorded action labels kept); seeds10_images_kept_shift_min_5 = the same with --synthesize-images false (recorded images kept); each against seeds10_phrased_shift_min_5 (entry 17, full fixed synthesis) and seeds10_init_shift_min_5 (no synthesis, from its kept rates). Same 2,483 inits in order."
