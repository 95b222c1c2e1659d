// @vitest-environment jsdom
/**
 * LaTeX with user text in it renders as text: no link, no image, no class or id of the author's
 * choosing, no script, and a `\def` loop or a huge box ends with an error instead of hanging.
 */
import { describe, expect, it } from "vitest";
import { renderTex } from "./tex";

/** The rendered HTML, parsed, so that what is checked is elements and attributes, not substrings. */
function dom(latex: string, display = false): HTMLElement {
  const host = document.createElement("div");
  host.innerHTML = renderTex(latex, display);
  return host;
}

function assertInert(host: HTMLElement): void {
  expect(host.querySelectorAll("a, img, iframe, script, svg foreignObject, object, embed").length).toBe(0);
  for (const el of host.querySelectorAll("*")) {
    for (const attr of el.getAttributeNames()) {
      expect(attr.startsWith("on"), `${attr} on ${el.tagName}`).toBe(false);
      expect(["href", "src", "srcdoc", "id", "data-x"]).not.toContain(attr);
    }
    expect(el.getAttribute("class") ?? "").not.toMatch(/\bpwn\b/);
    expect(el.getAttribute("style") ?? "").not.toMatch(/url\(|expression/i);
  }
}

const PAYLOADS = [
  String.raw`\href{javascript:window.__pwned=1}{x}`,
  String.raw`\url{javascript:window.__pwned=1}`,
  String.raw`\includegraphics{http://example.invalid/x.png}`,
  String.raw`\htmlClass{pwn}{x} \htmlId{pwn}{y} \htmlData{x=1}{z} \htmlStyle{background:url(x)}{w}`,
  String.raw`\text{<img src=x onerror="window.__pwned=1">}`,
  String.raw`x = \text{<iframe srcdoc="<script>parent.__pwned=1</script>">}`,
];

describe("renderTex", () => {
  it.each(PAYLOADS)("renders %s without any active element or attribute", (latex) => {
    assertInert(dom(latex));
    assertInert(dom(latex, true));
  });

  it("shows markup in text as its characters", () => {
    const host = dom(String.raw`\text{<img src=x onerror="window.__pwned=1">}`);
    expect(host.textContent).toContain("<img src=x onerror=");
  });

  it("stops a \\def loop and a huge box with an error, quickly", () => {
    for (const latex of [String.raw`\def\a{\a\a}\a`, String.raw`\def\a{xx}\def\b{\a\a\a\a}\def\c{\b\b\b\b}\def\d{\c\c\c\c}\def\e{\d\d\d\d}\e\e\e\e`]) {
      const host = dom(latex);
      expect(host.querySelector(".katex-error")).not.toBeNull();
    }
    const big = dom(String.raw`\rule{100000em}{100000em}`);
    expect(big.querySelector('[style*="100000"]')).toBeNull();
  });

  it("still sets what the backend sends: escaped labels, Greek and module superscripts", () => {
    const host = dom(String.raw`\dot{p}_{JA}^{\mathrm{link1}} = \text{\textbackslash{}href\{javascript:x\}\{y\} θ} - \theta_{A}`, true);
    expect(host.querySelector(".katex-error")).toBeNull();
    expect(host.textContent).toMatch(/\\href\{javascript:x\}\{y\}\sθ/); // text mode spaces are no-break spaces
    assertInert(host);
  });
});
