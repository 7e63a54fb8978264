"""Derives PROJECTED_AUTOCORRELATION in src/variance.rs.

The projected noise weights coefficient c at point p by Phi(P (p - c)), with Phi the tensor
quadratic B-spline and P = I - n n^T / 2.  Its mean square over positions is
sum_delta R(delta) K_n(delta), with R the tile's autocorrelation and
K_n(delta) = 2 * prod_i B5(P delta)_i (B5: the centred quintic B-spline, the quadratic's
autocorrelation; 2 = 1 / det P).  This script averages K_n over uniformly distributed normals
(Gauss-Legendre in z times a uniform grid in phi) for every lag class 0 <= a <= b <= c <= 5.

    python3 tools/projected_kernel.py 160 320    # about 30 s; the values used in the crate

Halving the resolution (80 160) changes no value by more than 1e-12.
"""
import math, sys
from math import comb
def b5(x):
    s=0.0
    for k in range(7):
        t=x+3-k
        if t>0: s+=(-1)**k*comb(6,k)*t**5
    return s/120.0
def gl(n):
    # Gauss-Legendre nodes/weights on [-1,1]
    xs=[];ws=[]
    for i in range(1,n+1):
        x=math.cos(math.pi*(i-0.25)/(n+0.5))
        for _ in range(100):
            p0,p1=1.0,x
            for k in range(2,n+1):
                p0,p1=p1,((2*k-1)*x*p1-(k-1)*p0)/k
            dp=n*(x*p1-p0)/(x*x-1)
            dx=p1/dp; x-=dx
            if abs(dx)<1e-15: break
        xs.append(x); ws.append(2/((1-x*x)*dp*dp))
    return xs,ws
def kbar(d, nz, nphi):
    xs,ws=gl(nz)
    tot=0.0
    for z,w in zip(xs,ws):
        r=math.sqrt(max(0,1-z*z))
        acc=0.0
        for j in range(nphi):
            ph=2*math.pi*(j+0.5)/nphi
            n=(r*math.cos(ph), r*math.sin(ph), z)
            dot=n[0]*d[0]+n[1]*d[1]+n[2]*d[2]
            v=1.0
            for i in range(3):
                v*=b5(d[i]-n[i]*dot/2)
                if v==0: break
            acc+=v
        tot+=w*acc/nphi
    # E over the sphere = (1/2) int dz (1/(2 pi)) int dphi; times 1/det P = 2.
    return 2 * (tot / 2)
nz,nphi=int(sys.argv[1]),int(sys.argv[2])
out=[]
for a in range(6):
    for b in range(a,6):
        for c in range(b,6):
            out.append(((a,b,c),kbar((a,b,c),nz,nphi)))
for k,v in out: print(k, repr(v))
