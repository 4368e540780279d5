#!/usr/bin/env python3
# Do two builds render the same images in distribution? For every suite scene and pt/bdpt/mlt, K seeds
# with each binary, then a Welch t-test per image region. Needs numpy, scipy and OpenEXR (pip).
# Usage, from the project root: scripts/agree.py OLD_BINARY NEW_BINARY K
# Old vs new seed derivation: K seeds per build per scene and integrator, Welch t-test of the mean
# luminance of each of 16 image regions (4x4 grid), Bonferroni-corrected over all tests at alpha 0.01.
import subprocess, sys, os, numpy as np, OpenEXR
from scipy import stats
old, new, K = sys.argv[1], sys.argv[2], int(sys.argv[3])
scenes = sorted(f[:-4] for f in os.listdir('scenes') if f.endswith('.ron'))
out = '/tmp/seedcheck'; os.makedirs(out, exist_ok=True)
def lum(path):
    with OpenEXR.File(path) as f:
        ch = f.channels()
        rgb = ch['RGB'].pixels if 'RGB' in ch else np.dstack([ch[c].pixels for c in 'RGB'])
    return 0.2126*rgb[...,0] + 0.7152*rgb[...,1] + 0.0722*rgb[...,2]
def regions(img, g=4):
    h, w = img.shape
    return np.array([img[i*h//g:(i+1)*h//g, j*w//g:(j+1)*w//g].mean() for i in range(g) for j in range(g)])
results = []
for sc in scenes:
    for integ in ['pt', 'bdpt', 'mlt']:
        budget = ['--mutations-per-pixel', '8'] if integ == 'mlt' else ['--spp', '4']
        r = {}
        for tag, binary in [('old', old), ('new', new)]:
            vals = []
            for k in range(K):
                p = f'{out}/{sc}-{integ}-{tag}-{k}.exr'
                subprocess.run([binary, 'render', f'scenes/{sc}.ron', '-o', p, '--integrator', integ, *budget,
                                '--seed', str(100 + k), '--threads', '2', '--quiet'], check=True, capture_output=True)
                vals.append(regions(lum(p)))
            r[tag] = np.array(vals)
        t, pv = stats.ttest_ind(r['old'], r['new'], equal_var=False, axis=0)
        pv = np.nan_to_num(pv, nan=1.0)
        results.append((sc, integ, pv.min(), np.abs(np.nan_to_num(t)).max(), r['old'].mean(), r['new'].mean()))
        print(f'{sc:18} {integ:5} min p {pv.min():.2e}  max |t| {np.abs(np.nan_to_num(t)).max():.2f}  mean lum old {r["old"].mean():.5f} new {r["new"].mean():.5f}', flush=True)
ntests = 16 * len(results)
worst = min(x[2] for x in results)
print(f'{ntests} tests; smallest p {worst:.2e}; Bonferroni threshold 0.01/{ntests} = {0.01/ntests:.2e}: ' + ('AGREE' if worst > 0.01/ntests else 'DIFFER'))
