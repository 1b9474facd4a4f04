window.MathJax = {
  tex: {inlineMath: [["\\(", "\\)"]], displayMath: [["\\[", "\\]"]], processEscapes: true, processEnvironments: true},
  options: {ignoreHtmlClass: ".*|", processHtmlClass: "arithmatex", enableMenu: false},
  // the bundled component has every extension it needs: nothing is fetched (the site works offline)
  loader: {load: []},
  svg: {fontCache: "global"}
};
document$.subscribe(() => { MathJax.typesetPromise() })
