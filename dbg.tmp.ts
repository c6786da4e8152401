import { startBrowserHarness } from '/work/wt/explorer-ui/tests/browser/harness.ts';
const h = await startBrowserHarness();
const { page, errors } = await h.openPage({ waitForReady: false });
page.on('console', (m) => console.log('console', m.type(), m.text()));
await page.waitForTimeout(15000);
console.log('errors', errors);
console.log(await page.locator('#status').innerText());
await h.close();
