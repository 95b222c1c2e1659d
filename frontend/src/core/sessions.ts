/**
 * How the Sessions dialog names a signed-in browser and its times: "Chrome on Linux" rather
 * than a User-Agent string of a hundred characters (which stays in the row's tooltip), and
 * "signed in 2026-12-25 04:22 UTC · last used 09:10 UTC" (the date once when both are the
 * same day). The User-Agent is whatever the browser (or anyone) sent: only read, never trusted.
 */

const BROWSERS: [RegExp, string][] = [
  [/\bEdg(?:e|A|iOS)?\//, "Edge"],
  [/\bOPR\//, "Opera"],
  [/\bFirefox\/|\bFxiOS\//, "Firefox"],
  [/\bHeadlessChrome\//, "Headless Chrome"],
  [/\bChrom(?:e|ium)\/|\bCriOS\//, "Chrome"],
  [/\bSafari\//, "Safari"],
  [/^curl\//, "curl"],
  [/^python-httpx\/|^python-requests\//, "Python script"],
];

const SYSTEMS: [RegExp, string][] = [
  [/\biPhone\b/, "iPhone"],
  [/\biPad\b/, "iPad"],
  [/\bAndroid\b/, "Android"],
  [/\bCrOS\b/, "ChromeOS"],
  [/\bWindows\b/, "Windows"],
  [/\bMac OS X\b|\bMacintosh\b/, "macOS"],
  [/\bLinux\b/, "Linux"],
];

/** "Chrome on Linux", "Safari on iPhone", "Firefox", or "A browser" when nothing is known. */
export function browserName(userAgent: string): string {
  const ua = userAgent.slice(0, 300);
  const browser = BROWSERS.find(([re]) => re.test(ua))?.[1];
  const system = SYSTEMS.find(([re]) => re.test(ua))?.[1];
  if (browser && system) return `${browser} on ${system}`;
  return browser ?? (system ? `A browser on ${system}` : "A browser");
}

function minute(at: string): [string, string] {
  // the server's times: "2026-12-25T04:22:31.123456Z"
  const m = /^(\d{4}-\d{2}-\d{2})T(\d{2}:\d{2})/.exec(at);
  return m ? [m[1], m[2]] : ["", at.slice(0, 20)];
}

/** "signed in 2026-12-25 04:22 UTC · last used 09:10 UTC" (last used's date only when another day). */
export function sessionTimes(createdAt: string, lastSeenAt: string): string {
  const [d0, t0] = minute(createdAt);
  const [d1, t1] = minute(lastSeenAt);
  return `signed in ${d0} ${t0} UTC · last used ${d1 === d0 ? "" : d1 + " "}${t1} UTC`;
}
