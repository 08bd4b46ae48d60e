/**
 * npm run bench: every benchmark, printed as tables of medians (and 95th percentiles / ratios).
 * `npm run bench -- deform bbw` runs only the named ones.
 */
const all: Record<string, () => Promise<{ run: () => Promise<void> }>> = {
  deform: () => import('./deform'),
  mesh: () => import('./mesh'),
  bbw: () => import('./bbw' as string),
  physics: () => import('./physics'),
  scenes: () => import('./scenes' as string),
  'scenes-browser': () => import('./scenes-browser' as string),
  export: () => import('./export' as string),
  raster: () => import('./raster' as string),
};

const wanted = process.argv.slice(2).filter((a) => !a.startsWith('-'));
// The browser bench starts Chromium: only when asked for by name.
for (const name of wanted.length ? wanted : Object.keys(all).filter((k) => k !== 'scenes-browser')) {
  const load = all[name];
  if (!load) {
    console.error(`bench: no benchmark "${name}" (have: ${Object.keys(all).join(', ')})`);
    process.exit(2);
  }
  let mod;
  try {
    mod = await load();
  } catch (e) {
    console.log(`\n## ${name}: not available (${(e as Error).message.split('\n')[0]})`);
    continue;
  }
  await mod.run();
}

export {};
