# Dual-layer space frames (Chapter 5) on built-in shapes: a hemisphere dome (dual layer closed up
# to the border, the default), the dissertation's open layer, and, with merged close nodes, the
# same dome again. Sourced by scripts/demo.sh with $FACET and $OUT set.
"$FACET" generate hemisphere -r 6 -o "$OUT/sf-hemisphere.obj" --quiet
"$FACET" spaceframe "$OUT/sf-hemisphere.obj" -o "$OUT/spaceframe-hemisphere" --offset 0.08
"$FACET" spaceframe "$OUT/sf-hemisphere.obj" -o "$OUT/spaceframe-hemisphere-open" --offset 0.08 \
  --boundary open
"$FACET" spaceframe "$OUT/sf-hemisphere.obj" -o "$OUT/spaceframe-hemisphere-merged" --offset 0.08 \
  --close 0.12 --merge-close 0.105
