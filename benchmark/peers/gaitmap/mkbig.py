# Writes an IMU CSV of N rows for the whole-process timing of `footmark ins`
# (docs/benchmarks/ins.md): the rows of a pyshoe .mat trial repeated, time continuing at
# 200 Hz, 6 decimals. Usage: python mkbig.py TRIAL.mat N OUT.csv (needs scipy: use the
# gaitmap venv of run.sh).
import sys, scipy.io as sio
m = sio.loadmat(sys.argv[1]); imu = m["imu"]; n = int(sys.argv[2])
with open(sys.argv[3], "w") as f:
    f.write("t,ax,ay,az,gx,gy,gz\n")
    for k in range(n):
        r = imu[k % len(imu)]
        f.write("%.5f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n" % (k * 0.005, *r))
