import { describe, expect, it } from "vitest";
import { browserName, sessionTimes } from "./sessions";

describe("browserName", () => {
  it("names the common browsers and systems", () => {
    expect(browserName("Mozilla/5.0 (X11; Linux x86_64) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/126.0.0.0 Safari/537.36")).toBe("Chrome on Linux");
    expect(browserName("Mozilla/5.0 (iPhone; CPU iPhone OS 17_0 like Mac OS X) AppleWebKit/605.1.15 (KHTML, like Gecko) Version/17.0 Mobile/15E148 Safari/604.1")).toBe("Safari on iPhone");
    expect(browserName("Mozilla/5.0 (Windows NT 10.0; Win64; x64; rv:127.0) Gecko/20100101 Firefox/127.0")).toBe("Firefox on Windows");
    expect(browserName("Mozilla/5.0 (Windows NT 10.0; Win64; x64) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/126.0.0.0 Safari/537.36 Edg/126.0.0.0")).toBe("Edge on Windows");
    expect(browserName("Mozilla/5.0 (Macintosh; Intel Mac OS X 10_15_7) AppleWebKit/605.1.15 (KHTML, like Gecko) Version/17.4 Safari/605.1.15")).toBe("Safari on macOS");
    expect(browserName("Mozilla/5.0 (Linux; Android 14) AppleWebKit/537.36 (KHTML, like Gecko) Chrome/126.0 Mobile Safari/537.36")).toBe("Chrome on Android");
    expect(browserName("python-httpx/0.27.0")).toBe("Python script");
  });
  it("says little about what it does not know, and nothing of a hostile string", () => {
    expect(browserName("")).toBe("A browser");
    expect(browserName("<img src=x onerror=alert(1)>")).toBe("A browser");
    expect(browserName("Something (Linux)")).toBe("A browser on Linux");
  });
});

describe("sessionTimes", () => {
  it("gives the date once when both times are the same day", () => {
    expect(sessionTimes("2026-12-25T04:22:31.123456Z", "2026-12-25T09:10:02.000001Z")).toBe("signed in 2026-12-25 04:22 UTC · last used 09:10 UTC");
    expect(sessionTimes("2026-12-24T23:59:00.000000Z", "2026-12-25T00:01:00.000000Z")).toBe("signed in 2026-12-24 23:59 UTC · last used 2026-12-25 00:01 UTC");
  });
});
