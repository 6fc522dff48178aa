"""The mesh-ness figures of pcl_fan_mesh_compare's table agree with eval_mesh.py's within 1 %.

usage: check_compare_topology.py COMPARE_TOOL EVAL_MESH_PY HORSE_PLY WORK_DIR

Runs the compare tool on the horse with the horse as its ground truth, writing its meshes, then
eval_mesh.py on each mesh written, and checks every row's topology figures (edge usage, non-manifold
vertices, inconsistent edges, components, boundary loops, area ratio) against eval_mesh.py's. A
printed figure agrees when it lies within 1 % of eval_mesh.py's, or within the rounding of its last
printed digit. Exits 77 (skipped) when the horse, eval_mesh.py or Open3D is absent.
"""
import json
import os
import subprocess
import sys

SKIPPED = 77
# the table's rows and the files -out writes them to
FILES = {'FM manifold': 'fan_mesh_manifold.ply', 'FM fans': 'fan_mesh_fans.ply',
         'FM fans (FLANN)': 'fan_mesh_fans_flann.ply',
         'FM fans (SortedAxis)': 'fan_mesh_fans_sorted_axis.ply', 'GP3': 'gp3.ply', 'AFSR': 'afsr.ply'}
# the table's columns and eval_mesh.py's keys for them
FIGURES = {'triangles': 'triangles', 'duplicates': 'duplicate_triangles',
           'non-manifold edge %': 'nonmanifold_edge_pct', 'boundary edge %': 'boundary_edge_pct',
           'non-manifold vertex %': 'nonmanifold_vertex_pct',
           'inconsistent edge %': 'inconsistent_edge_pct', 'components': 'components',
           'boundary loops': 'boundary_loops', 'area ratio': 'area_ratio'}


def skip(reason):
    print(f'skipped: {reason}')
    sys.exit(SKIPPED)


def read_table(text):
    """{row name: {column title: printed cell}} of the tool's Markdown table."""
    lines = [line for line in text.splitlines() if line.startswith('|')]
    titles = [cell.strip() for cell in lines[0].strip('|').split('|')]
    rows = {}
    for line in lines[2:]:
        cells = [cell.strip() for cell in line.strip('|').split('|')]
        rows[cells[0]] = dict(zip(titles, cells))
    return rows


def agrees(printed, reference):
    """Within 1 % of the reference, or within half a unit of the printed cell's last digit."""
    value = float(printed)
    decimals = len(printed.split('.')[1]) if '.' in printed else 0
    return abs(value - reference) <= max(0.01 * abs(reference), 0.5 * 10.0 ** -decimals + 1e-12)


def main():
    compare, eval_mesh, horse, work = sys.argv[1:5]
    if not os.path.exists(horse) or not os.path.exists(eval_mesh):
        skip(f'no {horse} or {eval_mesh} (../shared is absent)')
    try:
        import open3d  # noqa: F401  (eval_mesh.py needs it)
    except ImportError:
        skip(f'python3-open3d is not installed for {sys.executable}')
    os.makedirs(work, exist_ok=True)
    run = subprocess.run([compare, horse, '-gt', horse, '-runs', '1', '-out', work],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f'{compare} failed ({run.returncode}): {run.stderr}')
    print(run.stdout)
    rows = read_table(run.stdout)
    failures = 0
    for name, row in rows.items():
        if name not in FILES:
            sys.exit(f'unknown row {name!r}')
        result = subprocess.run([sys.executable, eval_mesh, horse, os.path.join(work, FILES[name]),
                                 '--json', '--samples', '2000'], capture_output=True, text=True)
        if result.returncode != 0:
            sys.exit(f'eval_mesh.py failed on {FILES[name]}: {result.stderr}')
        reference = json.loads(result.stdout)
        for title, key in FIGURES.items():
            ok = agrees(row[title], reference[key])
            failures += 0 if ok else 1
            print(f'{name:22s} {title:22s} table {row[title]:>10s}  eval_mesh.py {reference[key]:.6g}'
                  f'{"" if ok else "  <- differs by more than 1 %"}')
    expected = {'FM manifold', 'FM fans', 'GP3'}
    if not expected <= rows.keys():
        sys.exit(f'rows {sorted(rows)} lack one of {sorted(expected)}')
    if failures:
        sys.exit(f'{failures} figures differ from eval_mesh.py by more than 1 %')
    print(f'{len(rows)} rows x {len(FIGURES)} figures agree with eval_mesh.py within 1 %')


if __name__ == '__main__':
    main()
