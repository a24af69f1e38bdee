# The hydrostatic plate of O'Connor & Rogers (2021) as 2-D plane-strain linear elasticity:
# biquadratic (Q9) finite elements, 3x3 Gauss points, both end faces fixed (u = v = 0 on
# x = 0 and x = L), the column's pressure rho_f g H on the top face and the plate's weight as
# a body force. Prints the mid-span deflection (the mean of v across the thickness at
# x = L/2, as the SPH cases measure it) against plate theory q L^4 / (384 D), and writes
# hydrostatic_plate_plane_strain_fem.csv beside this file. Needs numpy and scipy.
import numpy as np, scipy.sparse as sp, scipy.sparse.linalg as spl, sys
E, nu, L, t = 67.5e9, 0.3, 1.0, 0.05
rho_s, rho_f, g, H = 2700.0, 1000.0, 9.81, 2.0
lam = E*nu/((1+nu)*(1-2*nu)); mu = E/(2*(1+nu))
C = np.array([[lam+2*mu, lam, 0], [lam, lam+2*mu, 0], [0, 0, mu]])
q = g*(rho_f*H + rho_s*t); D = E*t**3/(12*(1-nu**2)); theory = q*L**4/(384*D)
def run(nx, ny):
    NX, NY = 2*nx+1, 2*ny+1
    xs, ys = np.linspace(0, L, NX), np.linspace(-t/2, t/2, NY)
    nid = lambda i, j: j*NX + i
    gp = np.array([-np.sqrt(0.6), 0, np.sqrt(0.6)]); gw = np.array([5, 8, 5])/9
    def N1(s): return np.array([s*(s-1)/2, 1-s*s, s*(s+1)/2])
    def dN1(s): return np.array([s-0.5, -2*s, s+0.5])
    hx, hy = L/nx, t/ny
    # element stiffness (all elements equal: rectangular, same size)
    Ke = np.zeros((18, 18)); fe_body = np.zeros(18)
    for a, wa in zip(gp, gw):
        for b, wb in zip(gp, gw):
            Nx, Ny, dNx, dNy = N1(a), N1(b), dN1(a)*2/hx, dN1(b)*2/hy
            Bm = np.zeros((3, 18)); Nn = np.zeros(9)
            for jj in range(3):
                for ii in range(3):
                    k = jj*3+ii
                    dx_, dy_ = dNx[ii]*Ny[jj], Nx[ii]*dNy[jj]
                    Bm[0, 2*k] = dx_; Bm[1, 2*k+1] = dy_; Bm[2, 2*k] = dy_; Bm[2, 2*k+1] = dx_
                    Nn[k] = Nx[ii]*Ny[jj]
            wdet = wa*wb*hx*hy/4
            Ke += Bm.T @ C @ Bm * wdet
            fe_body[1::2] += -rho_s*g*Nn*wdet
    rows, cols, vals = [], [], []
    F = np.zeros(2*NX*NY)
    for ey in range(ny):
        for ex in range(nx):
            nodes = [nid(2*ex+ii, 2*ey+jj) for jj in range(3) for ii in range(3)]
            dofs = np.array([[2*n, 2*n+1] for n in nodes]).ravel()
            rows.append(np.repeat(dofs, 18)); cols.append(np.tile(dofs, 18)); vals.append(Ke.ravel())
            F[dofs] += fe_body
    # top traction -rho_f g H on y = t/2 (1-D quadratic edge elements)
    w_edge = np.array([1, 4, 1])/6*hx
    for ex in range(nx):
        for ii in range(3):
            F[2*nid(2*ex+ii, NY-1)+1] += -rho_f*g*H*w_edge[ii]
    K = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(F.size, F.size))
    fixed = np.array([[2*nid(i, j), 2*nid(i, j)+1] for j in range(NY) for i in (0, NX-1)]).ravel()
    free = np.setdiff1d(np.arange(F.size), fixed)
    u = np.zeros(F.size); u[free] = spl.spsolve(K[free][:, free].tocsc(), F[free])
    im = nx  # node column at x = L/2
    v = np.array([u[2*nid(im, j)+1] for j in range(NY)])
    wy = np.zeros(NY)
    for ey in range(ny): wy[2*ey:2*ey+3] += np.array([1, 4, 1])/6
    return (v*wy).sum()/ny
print(f"plate theory {theory:.5e} m (q = {q:.1f} N/m2)")
rows = []
for nx, ny in [(100, 2), (200, 4), (400, 8), (800, 8), (800, 16)]:
    w = -run(nx, ny)
    rows.append(f"{nx},{ny},{w:.6e},{theory:.6e},{w/theory-1:.5f}")
    print(f"Q9 {nx}x{ny}: mid-span mean deflection {w:.6e} m, {100*(w/theory-1):+.3f}% of plate theory")
import pathlib
path = pathlib.Path(__file__).with_suffix(".csv")
path.write_text(
    "# Hydrostatic plate (O'Connor & Rogers 2021: 1 m x 0.05 m, E = 67.5 GPa, nu = 0.3,\n"
    "# rho_s = 2700, under 2 m of water, g = 9.81) as plane-strain linear elasticity, end faces\n"
    "# fixed: mid-span deflection (thickness mean, m, downwards positive) by Q9 finite elements\n"
    "# of nx x ny elements, against plate theory q L^4/(384 D). Computed by\n"
    "# hydrostatic_plate_plane_strain_fem.py (this directory).\n"
    "nx,ny,deflection,plate_theory,relative_to_plate_theory\n" + "\n".join(rows) + "\n")
