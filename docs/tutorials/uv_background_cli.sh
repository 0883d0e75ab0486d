# Tutorial: a UV background on the command line (--uvb accepts the same strings as the API).
coolkit curve --uvb powerlaw:J21=0.1,alpha=1 --nH 1e-4 --T 1e4:1e5:3
coolkit curve --uvb kwh96 --z 3 --nH 1e-4 --T 1e4:1e5:3
if [ -f "$COOLKIT_DOCS_REFERENCE/TREECOOL_fg20" ]; then
  coolkit curve --uvb "treecool:$COOLKIT_DOCS_REFERENCE/TREECOOL_fg20" --z 3 --nH 1e-4 --T 1e4:1e5:3
else
  echo "NOTE: TREECOOL_fg20 not found in $COOLKIT_DOCS_REFERENCE; skipping the TREECOOL example."
fi
