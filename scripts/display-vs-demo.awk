# eval stability's display orientation against what `riftlab demo` showed: reads `riftlab eval stability LOG --out D
# --csv`'s D/stability_NAME.csv (t_s,q_w,q_x,q_y,q_z,...) and then the demo's frames.csv (pose_t_s in field 11,
# q_w..q_z in 12-15: the display orientation of the newest sample), looks each frame's pose up at the same sample
# time and prints the largest coefficient difference. Exit 0 when every frame (and `frames` of them, if given) was
# found with a difference under 1e-6 (both files write the coefficients with 9 decimals, w >= 0).
# Usage: awk -F, [-v frames=N] -f scripts/display-vs-demo.awk EVAL_CSV FRAMES_CSV
NR == FNR { if (FNR > 1) q[$1] = $2 "," $3 "," $4 "," $5; next }
FNR > 1 {
    n++
    if (!($11 in q)) { missing++; next }
    split(q[$11], e, ",")
    d = 0
    for (i = 1; i <= 4; i++) { x = e[i] - $(11 + i); if (x < 0) x = -x; if (x > d) d = x }
    if (d > worst) worst = d
    matched++
}
END {
    printf "%d frames, %d at a sample time of eval stability, %d not; largest |dq| %.3g\n", n, matched, missing, worst
    exit (matched > 0 && matched == n && (frames == "" || n == frames) && worst < 1e-6) ? 0 : 1
}
